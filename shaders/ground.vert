#version 450
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

// The ground: a square of half extent ground.y centred under the mesh, tessellated into
// kGroundQuads x kGroundQuads quads from gl_VertexIndex (6 vertices per quad, no buffers).
// Everything but the faint grid lines is evaluated here, per vertex, so the fragment shader is a
// few instructions (lavapipe shades every ground pixel on the CPU): the Lambert-lit colour, its
// fade into the background towards the edge, and the gamma encoding. The contact shadow is a
// separate multiplicative patch (shadow.vert).
const int kGroundQuads = 32;

layout(location = 0) out vec2 out_grid;     // world xz in grid-line periods
layout(location = 1) out vec3 out_color;    // gamma-encoded colour without the grid lines
layout(location = 2) out float out_lines;   // how strongly the grid lines show (1 - fade)

void main() {
  const ivec2 corners[6] = ivec2[](ivec2(0, 0), ivec2(1, 0), ivec2(1, 1), ivec2(0, 0), ivec2(1, 1), ivec2(0, 1));
  const int quad = gl_VertexIndex / 6;
  const ivec2 q = ivec2(quad % kGroundQuads, quad / kGroundQuads) + corners[gl_VertexIndex % 6];
  const vec2 c = vec2(q) * (2.0 / float(kGroundQuads)) - 1.0;  // -1..1 over the square
  const vec3 p = vec3(frame.ground.z + c.x * frame.ground.y, frame.ground.x, frame.ground.w + c.y * frame.ground.y);
  const float lit = frame.material.x + frame.material.y * max(-frame.light_dir.y, 0.0);
  const float fade = smoothstep(0.6, 1.0, length(c));
  out_color = encode_gamma(mix(frame.ground_color.rgb * lit, frame.background.rgb, fade));
  out_lines = 1.0 - fade;
  out_grid = p.xz / (frame.ground.y * 0.125);
  gl_Position = frame.view_proj * vec4(p, 1.0);
}
