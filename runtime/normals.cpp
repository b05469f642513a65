// Per-frame vertex normals for the renderer (area-weighted, as core's vertex_normals()).
#include "runtime/normals.h"

#include <cmath>

namespace boneless::runtime {

void VertexNormals::set_topology(std::size_t vertex_count, std::span<const Tri> triangles) {
  vertex_count_ = vertex_count;
  triangles_.assign(triangles.begin(), triangles.end());
  packed_.assign(vertex_count + 1 + 3 * triangles.size(), 0);
  std::uint32_t* offsets = packed_.data();
  for (const Tri& t : triangles)
    for (std::uint32_t v : t) offsets[v + 1]++;
  for (std::size_t v = 0; v < vertex_count; ++v) offsets[v + 1] += offsets[v];
  std::vector<std::uint32_t> fill(offsets, offsets + vertex_count);
  std::uint32_t* ids = packed_.data() + vertex_count + 1;
  for (std::size_t f = 0; f < triangles.size(); ++f)
    for (std::uint32_t v : triangles[f]) ids[fill[v]++] = static_cast<std::uint32_t>(f);
}

void VertexNormals::compute_interleaved(std::span<const Vec3f> positions, float* out, ThreadPool& pool) const {
  const std::uint32_t* offsets = packed_.data();
  const std::uint32_t* ids = packed_.data() + vertex_count_ + 1;
  const Tri* tris = triangles_.data();
  const Vec3f* p = positions.data();
  pool.parallel_for(vertex_count_, 4096, [&](std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v < end; ++v) {
      Vec3f n = Vec3f::Zero();
      for (std::uint32_t k = offsets[v]; k < offsets[v + 1]; ++k) {
        const Tri& t = tris[ids[k]];
        n += (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]);
      }
      const float len = n.norm();
      if (len > 0.0f) n /= len;
      float* o = out + 6 * v;
      o[0] = p[v].x(), o[1] = p[v].y(), o[2] = p[v].z();
      o[3] = n.x(), o[4] = n.y(), o[5] = n.z();
    }
  });
}

void VertexNormals::copy_positions(std::span<const Vec3f> positions, float* out, ThreadPool& pool) const {
  const Vec3f* p = positions.data();
  pool.parallel_for(vertex_count_, 16384, [&](std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v < end; ++v) {
      float* o = out + 6 * v;
      o[0] = p[v].x(), o[1] = p[v].y(), o[2] = p[v].z();
    }
  });
}

}  // namespace boneless::runtime
