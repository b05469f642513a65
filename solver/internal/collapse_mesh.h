// Dynamic triangle connectivity for half-edge collapses (the bake's simplifier). Vertices keep
// their rest positions: a half-edge collapse v -> u removes v and re-attaches its triangles to u.
// Connectivity is per-vertex lists of incident triangles, so a collapse costs O(valence).
#pragma once

#include <span>
#include <vector>

#include "core/types.h"

namespace boneless::solver {

struct CollapseLimits {
  std::uint32_t max_valence = 12;  // valence of u after the collapse
  double min_normal_cos = 0.3;     // each moved triangle's normal may turn at most acos(this)
  double min_quality = 0.03;       // 4 sqrt(3) area / sum of squared edges of each moved triangle
};

class CollapseMesh {
 public:
  // `triangles` index into `positions`; triangles with repeated corners must not be passed.
  CollapseMesh(std::span<const Vec3d> positions, std::span<const Tri> triangles);

  std::size_t vertex_count() const { return positions_.size(); }
  std::size_t alive_count() const { return alive_count_; }
  bool alive(std::uint32_t v) const { return alive_[v] != 0; }
  const Vec3d& position(std::uint32_t v) const { return positions_[v]; }
  std::span<const std::uint32_t> faces_of(std::uint32_t v) const { return vertex_faces_[v]; }

  // The neighbours of v in counter-clockwise order (the closed ring, or the open fan from one
  // boundary neighbour to the other, `boundary` = true). Returns false, with `out` empty, when v
  // has no triangles or its triangles do not form a single consistently oriented fan.
  bool ring(std::uint32_t v, std::vector<std::uint32_t>& out, bool& boundary) const;

  // True when the half-edge collapse v -> u keeps the mesh manifold (link condition, no
  // duplicate triangles, a boundary vertex only slides along a boundary edge), keeps every moved
  // triangle unflipped and non-degenerate, and keeps u's valence within limits.
  bool can_collapse(std::uint32_t v, std::uint32_t u, const CollapseLimits& limits) const;

  // Performs v -> u (the caller checked can_collapse).
  void collapse(std::uint32_t v, std::uint32_t u);

  // Triangles still alive, in their original order.
  std::vector<Tri> alive_triangles() const;

 private:
  std::vector<Vec3d> positions_;
  std::vector<Tri> faces_;
  std::vector<std::uint8_t> face_alive_;
  std::vector<std::vector<std::uint32_t>> vertex_faces_;
  std::vector<std::uint8_t> alive_;
  std::size_t alive_count_ = 0;
};

}  // namespace boneless::solver
