#version 450
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

// Blinn-Phong: c = albedo * (ambient + diffuse * max(N.L, 0)) + specular * max(N.H, 0)^shininess,
// N flipped towards the viewer on back faces, L = -light_dir, H = normalize(L + V), then gamma 2.2.
layout(location = 0) in vec3 in_world;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec2 in_uv;
layout(location = 0) out vec4 out_color;

layout(set = 0, binding = 1) uniform sampler2D base_texture;
layout(push_constant) uniform Push { vec4 flat_color; } push;  // a > 0: draw flat (wireframe)

void main() {
  if (push.flat_color.a > 0.0) {
    out_color = vec4(push.flat_color.rgb, 1.0);
    return;
  }
  vec3 n = normalize(in_normal);
  vec3 v = normalize(frame.camera_pos.xyz - in_world);
  if (dot(n, v) < 0.0) n = -n;
  vec3 l = -frame.light_dir.xyz;
  vec3 h = normalize(l + v);
  vec3 albedo = frame.base_color.rgb;
  if (frame.base_color.a > 0.5) albedo *= texture(base_texture, in_uv).rgb;
  float diffuse = max(dot(n, l), 0.0);
  float specular = diffuse > 0.0 ? pow(max(dot(n, h), 0.0), frame.material.w) : 0.0;
  vec3 c = albedo * (frame.material.x + frame.material.y * diffuse) + frame.material.z * specular;
  out_color = vec4(encode_gamma(c), 1.0);
}
