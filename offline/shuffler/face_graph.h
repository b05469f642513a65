// Triangle adjacency and per-triangle geometry for the segmentation: neighbour across each
// edge (from core/halfedge.h), edge lengths and the chapter's per-triangle samples (centroid,
// outward normal, area). Built once per mesh; every later stage reads it.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/types.h"
#include "offline/shuffler/growing_part.h"

namespace boneless::shuffler {

struct FaceGraph {
  std::size_t face_count = 0;
  // neighbour[3f+k]: the triangle across edge (corner k, corner k+1) of f; kInvalidIndex on a
  // boundary, a non-manifold edge, or for a degenerate triangle (repeated corner).
  std::vector<std::uint32_t> neighbour;
  std::vector<double> edge_length;  // 3 per triangle, same order
  FaceSamples samples;
  double diagonal = 0;  // bounding-box diagonal of the referenced vertices
  std::vector<bool> degenerate;  // repeated corner or zero area
};

// Triangles must index below positions.size() (validate_mesh checks file input). Triangles with
// a repeated corner are kept (marked degenerate, no neighbours) so labels stay in file order.
FaceGraph build_face_graph(std::span<const Vec3f> positions, std::span<const Tri> triangles);

// Cut weight of the edge (3f+k): its length, scaled down where the edge is concave and sharp
// (Katz-Tal angular distance, concave edges weighted 1, convex 0.1), so boundaries are cheap
// along creases a human would cut at (negative curvature minima, chapter 7).
std::vector<double> cut_weights(std::span<const Vec3f> positions, std::span<const Tri> triangles, const FaceGraph& g);

}  // namespace boneless::shuffler
