// The multiresolution hierarchy of the mean-value encoding (dissertation chapter 6; DESIGN.md
// "The solver"): non-marker vertices are removed by legal half-edge collapses in levels of
// independent sets, each removed vertex encoded against its ring at that moment, so a level
// decodes in parallel from the vertices that survive it. One snapshot of the mesh at about 3 %
// of the vertices (the optimisation level) keeps the full encoding of every vertex alive there.
#pragma once

#include <functional>
#include <span>
#include <vector>

#include "core/types.h"
#include "solver/internal/encoding.h"

namespace boneless {
class ThreadPool;
}

namespace boneless::solver {

// A set of encoded vertices in flat arrays (the per-frame layout). Entry k encodes vertex
// vertices[k] against ring ids ring[offsets[k] .. offsets[k+1]); weights has one entry per ring
// id (zeros for boundary and kNone encodings).
struct EncodedSet {
  std::vector<std::uint32_t> vertices;
  std::vector<std::uint32_t> offsets{0};
  std::vector<std::uint32_t> ring;
  std::vector<float> weights;
  std::vector<Vec3f> coef;
  std::vector<EncodingKind> kinds;

  std::size_t size() const { return vertices.size(); }
  std::uint32_t valence(std::size_t k) const { return offsets[k + 1] - offsets[k]; }
  // Appends vertex v with the given ring and encoding.
  void push(std::uint32_t v, std::span<const std::uint32_t> ring_ids, const VertexEncoding& enc);
  bool operator==(const EncodedSet&) const = default;
};

struct Hierarchy {
  std::uint32_t vertex_count = 0;          // welded vertices
  std::vector<std::uint32_t> markers;      // welded vertex ids of the markers (never removed)
  std::vector<EncodedSet> levels;          // in removal order: levels[0] is removed first (finest)
  std::uint32_t opt_level = 0;             // levels[0, opt_level) are removed before the snapshot
  EncodedSet opt;                          // every vertex alive at the snapshot, encoded in that mesh
  std::vector<std::uint32_t> base;         // vertices alive after the last level (markers included)
  bool operator==(const Hierarchy&) const = default;
};

struct BakeOptions {
  double opt_fraction = 0.03;  // size of the optimisation level, as a fraction of the vertices
  unsigned threads = 0;        // 0: hardware concurrency
  // Called with the fraction of the work done (0..1), from the calling thread.
  std::function<void(double)> progress;
};

// Builds the hierarchy of the welded mesh (positions, triangles) with the given marker vertices.
// Deterministic: the same input gives the same hierarchy whatever the thread count. Vertices
// that cannot be removed (non-manifold, degenerate ring, illegal collapses) stay in the base.
// Marker ids must be distinct and below positions.size() (BONELESS_ASSERT).
Hierarchy build_hierarchy(std::span<const Vec3d> positions, std::span<const Tri> triangles,
                          std::span<const std::uint32_t> markers, const BakeOptions& options);

// The full-resolution encoding of every vertex of the mesh (kNone where the ring is unusable):
// entry k encodes vertex k.
EncodedSet encode_mesh(std::span<const Vec3d> positions, std::span<const Tri> triangles);

// G(V) = 1/2 sum ||v_i - F_i(V)||^2 over every entry whose encoding is not kNone, markers
// included (eq. 6.3 sums over all of V; see gauss_newton.h). Deterministic sum.
double energy(const EncodedSet& set, std::span<const Vec3d> positions, ThreadPool* pool = nullptr);

}  // namespace boneless::solver
