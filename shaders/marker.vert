#version 450
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

// One screen-aligned square per marker (instanced, 6 vertices), viewport.z pixels across.
layout(location = 0) in vec3 in_marker;
layout(location = 0) out vec2 out_corner;

void main() {
  const vec2 corners[6] = vec2[](vec2(-1, -1), vec2(1, -1), vec2(1, 1), vec2(-1, -1), vec2(1, 1), vec2(-1, 1));
  vec2 c = corners[gl_VertexIndex];
  vec4 clip = frame.view_proj * vec4(in_marker, 1.0);
  clip.xy += c * frame.viewport.z / frame.viewport.xy * clip.w;
  out_corner = c;
  gl_Position = clip;
}
