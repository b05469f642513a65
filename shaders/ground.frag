#version 450
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

// Lambert-lit ground with a faint grid, darkened by the contact-shadow occlusion grid (blurred
// on the CPU, bilinear here), fading into the background towards its edge.
layout(location = 0) in vec3 in_world;
layout(location = 0) out vec4 out_color;

float cell(ivec2 c) {
  if (c.x < 0 || c.y < 0 || c.x >= kShadowGrid || c.y >= kShadowGrid) return 0.0;
  int i = c.y * kShadowGrid + c.x;
  return frame.occlusion[i >> 2][i & 3];
}

void main() {
  vec3 albedo = frame.ground_color.rgb;
  vec2 g = (in_world.xz - frame.shadow_grid.xy) / frame.shadow_grid.z - 0.5;
  float occ = 0.0;
  // Most of the ground lies outside the small grid under the mesh: skip the lookups there.
  if (frame.shadow_grid.w > 0.0 && all(greaterThan(g, vec2(-1.0))) && all(lessThan(g, vec2(float(kShadowGrid))))) {
    ivec2 g0 = ivec2(floor(g));
    vec2 f = g - vec2(g0);
    occ = mix(mix(cell(g0), cell(g0 + ivec2(1, 0)), f.x), mix(cell(g0 + ivec2(0, 1)), cell(g0 + ivec2(1, 1)), f.x), f.y);
  }
  vec2 line = abs(fract(in_world.xz / (frame.ground.y * 0.125) + 0.5) - 0.5);
  float grid = smoothstep(0.0, 0.02, min(line.x, line.y));
  albedo *= mix(0.85, 1.0, grid);
  float lit = frame.material.x + frame.material.y * max(-frame.light_dir.y, 0.0);
  vec3 c = albedo * lit * (1.0 - frame.shadow_grid.w * clamp(occ, 0.0, 1.0));
  float r = length(in_world.xz - frame.ground.zw) / frame.ground.y;
  c = mix(c, frame.background.rgb, smoothstep(0.6, 1.0, r));
  out_color = vec4(encode_gamma(c), 1.0);
}
