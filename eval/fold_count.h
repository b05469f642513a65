// Fold count: how many triangles of a deformed mesh are turned inside out relative to the rest
// mesh. A global rigid fit is no use for an articulated pose (a forearm turned 180 degrees is
// not folded), and neither is a rotation fitted to a few points around each triangle (it turns
// with a vertex pushed through the surface and then sees 2 of its 17 inverted triangles; see
// tests/eval/fold_count_test.cpp). So each triangle is judged by the triangles that share a vertex
// with it: among those whose normal agreed with its own at rest (positive dot product), a
// majority that now points against it (negative dot product) makes it inverted.
//
// Measured on hand-built folds (tests/eval/fold_count_test.cpp): exact on rigid motions,
// non-uniform stretch, smooth 90-170 degree bends and a 180 degree twist (none), on a vertex
// dragged past its ring in a plane and on vertices pushed through a sphere (exactly the turned
// triangles), and on dimples (none). Not seen: a flap folded over as a whole, whose inside agrees
// with itself; only the ends of its crease count.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/types.h"

namespace boneless::eval {

class FoldCounter {
 public:
  // Rest mesh (positions, triangles indexing them). Triangles of zero area at rest are never
  // counted; those that agree with none of their neighbours at rest (a scan's spike) count only
  // when they collapse.
  FoldCounter(std::span<const Vec3f> rest, std::span<const Tri> triangles);

  // Triangle ids inverted in `deformed` (same vertex count as the rest mesh, BONELESS_ASSERT),
  // ascending. A triangle that collapsed to zero area in `deformed` counts as inverted.
  std::vector<std::uint32_t> inverted(std::span<const Vec3f> deformed) const;

  std::size_t triangle_count() const { return tris_.size(); }

 private:
  std::vector<Tri> tris_;
  std::size_t vertex_count_ = 0;
  // For triangle f, voters_[first_[f] .. first_[f + 1]) are the triangles sharing a vertex with it
  // whose rest normal agreed with f's; a triangle with none is never judged.
  std::vector<std::uint32_t> first_;
  std::vector<std::uint32_t> voters_;
  std::vector<std::uint8_t> rest_area_;  // 1 where the rest triangle has an area
};

}  // namespace boneless::eval
