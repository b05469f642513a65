// The regions the chapter-7 segmentation grows by. The chapter adds one vertex (with its
// triangles) at a time; to keep a 100K-triangle mesh within seconds we first cluster the
// triangles into at most `max_units` small, compact patches that never cross a sharp concave
// edge, and grow by patches. With max_units >= the triangle count each triangle is its own
// unit, which is the chapter's loop at full resolution.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/types.h"
#include "offline/shuffler/face_graph.h"

namespace boneless::shuffler {

struct Units {
  std::vector<std::uint32_t> unit_of_face;
  std::vector<std::vector<std::uint32_t>> faces;       // per unit
  std::vector<std::vector<Vec3d>> points;              // per unit: its extreme corners (at most 10)
  std::vector<std::vector<std::uint32_t>> neighbours;  // per unit: edge-adjacent units
  std::size_t size() const { return faces.size(); }
};

// Clusters every triangle into a unit (breadth-first patches of about F / max_units
// triangles, stopped at edges whose dihedral is concave and sharper than 30 degrees).
Units build_units(std::span<const Vec3f> positions, std::span<const Tri> triangles, const FaceGraph& graph,
                  std::size_t max_units);

}  // namespace boneless::shuffler
