#version 450
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

// A square of half extent ground.y centred under the mesh, from gl_VertexIndex (6 vertices).
layout(location = 0) out vec3 out_world;

void main() {
  const vec2 corners[6] = vec2[](vec2(-1, -1), vec2(1, -1), vec2(1, 1), vec2(-1, -1), vec2(1, 1), vec2(-1, 1));
  vec2 c = corners[gl_VertexIndex];
  vec3 p = vec3(frame.ground.z + c.x * frame.ground.y, frame.ground.x, frame.ground.w + c.y * frame.ground.y);
  out_world = p;
  gl_Position = frame.view_proj * vec4(p, 1.0);
}
