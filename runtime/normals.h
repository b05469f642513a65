// Area-weighted vertex normals recomputed every frame, in parallel on the CPU: a vertex ->
// triangle adjacency (CSR) built once per topology lets each vertex sum its own triangles'
// cross products, so vertices are independent (no atomics, deterministic for any thread count).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/thread_pool.h"
#include "core/types.h"

namespace boneless::runtime {

class VertexNormals {
 public:
  // Builds the adjacency. Triangle indices must be < vertex_count (caller checks).
  void set_topology(std::size_t vertex_count, std::span<const Tri> triangles);

  // Writes 6 floats per vertex into `out` (position xyz, unit normal xyz; zero normal for an
  // isolated or degenerate-only vertex). positions.size() must equal the vertex count.
  void compute_interleaved(std::span<const Vec3f> positions, float* out, ThreadPool& pool) const;
  // Same, positions only (the compute-shader path fills the normals).
  void copy_positions(std::span<const Vec3f> positions, float* out, ThreadPool& pool) const;

  // offsets (vertex_count + 1) followed by triangle ids: the layout normals.comp reads.
  const std::vector<std::uint32_t>& packed_adjacency() const { return packed_; }
  std::size_t vertex_count() const { return vertex_count_; }
  // The triangles given to set_topology.
  std::span<const Tri> triangles() const { return triangles_; }

 private:
  std::size_t vertex_count_ = 0;
  std::vector<Tri> triangles_;
  std::vector<std::uint32_t> packed_;
};

}  // namespace boneless::runtime
