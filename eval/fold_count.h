// Fold count: how many triangles of a deformed mesh are turned inside out relative to the rest
// mesh. A global rigid fit is no use for an articulated pose (a forearm turned 180 degrees is
// not folded), so each triangle is judged in its own neighbourhood: the rotation that best maps
// the rest positions of the triangle's corners and of the far corners of its edge neighbours onto
// the deformed ones (Kabsch / Procrustes, 3 to 6 points), applied to the rest normal; the triangle
// is inverted when that rotated rest normal and its deformed normal point apart (dot < 0).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/types.h"

namespace boneless::eval {

class FoldCounter {
 public:
  // Rest mesh (positions, triangles indexing them). Degenerate rest triangles (zero area) are
  // never counted.
  FoldCounter(std::span<const Vec3f> rest, std::span<const Tri> triangles);

  // Triangle ids inverted in `deformed` (same vertex count as the rest mesh, BONELESS_ASSERT),
  // ascending. A triangle that collapsed to zero area in `deformed` counts as inverted.
  std::vector<std::uint32_t> inverted(std::span<const Vec3f> deformed) const;

  std::size_t triangle_count() const { return tris_.size(); }

 private:
  std::vector<Tri> tris_;
  std::vector<Vec3f> rest_;
  std::vector<Vec3d> rest_normal_;                  // unit, zero for degenerate triangles
  std::vector<std::array<std::uint32_t, 6>> points_;  // corners, then far corners (kInvalidIndex: none)
};

}  // namespace boneless::eval
