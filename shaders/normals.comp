#version 450
// Area-weighted vertex normals on the GPU: one invocation per vertex sums the (unnormalised)
// cross products of its triangles, read from a vertex->triangle adjacency (CSR), and writes the
// unit normal beside the position in the interleaved vertex buffer (x y z nx ny nz).
layout(local_size_x = 64) in;

layout(set = 0, binding = 0, std430) buffer Vertices { float v[]; } vertices;
layout(set = 0, binding = 1, std430) readonly buffer Triangles { uint t[]; } triangles;
layout(set = 0, binding = 2, std430) readonly buffer Adjacency { uint a[]; } adjacency;  // offsets[n+1], then triangle ids
layout(push_constant) uniform Push { uint vertex_count; } push;

vec3 position(uint i) { return vec3(vertices.v[6 * i], vertices.v[6 * i + 1], vertices.v[6 * i + 2]); }

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= push.vertex_count) return;
  uint begin = adjacency.a[i], end = adjacency.a[i + 1];
  vec3 n = vec3(0.0);
  for (uint k = begin; k < end; ++k) {
    uint f = adjacency.a[push.vertex_count + 1 + k];
    vec3 a = position(triangles.t[3 * f]), b = position(triangles.t[3 * f + 1]), c = position(triangles.t[3 * f + 2]);
    n += cross(b - a, c - a);
  }
  float len = length(n);
  n = len > 0.0 ? n / len : vec3(0.0);
  vertices.v[6 * i + 3] = n.x;
  vertices.v[6 * i + 4] = n.y;
  vertices.v[6 * i + 5] = n.z;
}
