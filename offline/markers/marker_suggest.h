// Marker suggestion: well-spread marker vertices for users who will place physical markers to
// match, and the marker choice of the accuracy harness. Weighted farthest-point sampling with
// geodesic (edge-graph) distances on the welded surface, biased toward extremities (geodesically
// far from the body's centre: head, hands, feet, tail) and toward high curvature (joints, bony
// landmarks), where a marker constrains the most.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/mesh.h"

namespace boneless::markers {

struct SuggestOptions {
  std::size_t count = 40;
  // Score of a candidate: geodesic distance to the nearest chosen marker times
  // (1 + extremity_weight * e + curvature_weight * c), e and c in [0, 1].
  double extremity_weight = 1.0;
  double curvature_weight = 0.5;
};

// Suggested markers on the welded mesh (positions, triangles): `count` distinct welded vertex
// ids, in the order chosen. Only the largest edge-connected component (by triangle count) is
// sampled, so eyes, teeth or helper geometry get no markers. Deterministic (ties go to the lower
// index). Throws InputError("", "", reason) when the mesh has no triangles or the component has
// fewer usable vertices than `count`; count 0 returns nothing.
std::vector<std::uint32_t> suggest_marker_vertices(std::span<const Vec3f> positions, std::span<const Tri> triangles,
                                                   const SuggestOptions& options);

// The same on a file mesh: welds it (bit-identical positions), suggests, and returns file vertex
// ids (the first file vertex of each welded vertex). Same errors.
std::vector<std::uint32_t> suggest_markers(const Mesh& mesh, const SuggestOptions& options);

// Default marker names for suggested markers: "M01", "M02", ... (width grows with the count).
std::vector<std::string> suggested_marker_names(std::size_t count);

}  // namespace boneless::markers
