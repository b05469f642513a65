#version 450
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

layout(location = 0) in vec2 out_corner;
layout(location = 0) out vec4 out_color;

void main() {
  float r = dot(out_corner, out_corner);
  if (r > 1.0) discard;
  vec3 c = mix(vec3(1.0, 0.55, 0.1), vec3(0.5, 0.2, 0.0), smoothstep(0.6, 1.0, r));
  out_color = vec4(encode_gamma(c), 1.0);
}
