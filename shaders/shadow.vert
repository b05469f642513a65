#version 450
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

// The contact shadow: a patch over the occlusion grid (runtime/contact_shadow.h), one vertex at
// the centre of every cell plus a ring of zero-occlusion vertices half a cell outside, so
// interpolating between vertices reproduces the bilinear lookup of the grid. Drawn over the
// ground with a multiplicative blend (dst *= src): the shadow darkens the linear ground colour
// by (1 - strength * occlusion), i.e. the gamma-encoded colour by that to the power 1/2.2.
// (kShadowGrid + 1)^2 quads, 6 vertices each, from gl_VertexIndex.
layout(location = 0) out vec3 out_factor;

float cell(ivec2 c) {
  if (c.x < 0 || c.y < 0 || c.x >= kShadowGrid || c.y >= kShadowGrid) return 0.0;
  const int i = c.y * kShadowGrid + c.x;
  return frame.occlusion[i >> 2][i & 3];
}

void main() {
  const ivec2 corners[6] = ivec2[](ivec2(0, 0), ivec2(1, 0), ivec2(1, 1), ivec2(0, 0), ivec2(1, 1), ivec2(0, 1));
  const int quads = kShadowGrid + 1;
  const int quad = gl_VertexIndex / 6;
  const ivec2 q = ivec2(quad % quads, quad / quads) + corners[gl_VertexIndex % 6] - ivec2(1);  // -1..kShadowGrid
  const vec2 xz = frame.shadow_grid.xy + (vec2(q) + 0.5) * frame.shadow_grid.z;
  const float occ = clamp(cell(q), 0.0, 1.0);
  const float fade = smoothstep(0.6, 1.0, length(xz - frame.ground.zw) / frame.ground.y);
  const float f = pow(max(1.0 - frame.shadow_grid.w * occ, 0.0), 1.0 / 2.2);
  out_factor = vec3(mix(f, 1.0, fade));  // the shadow fades with the ground
  gl_Position = frame.view_proj * vec4(xz.x, frame.ground.x, xz.y, 1.0);
}
