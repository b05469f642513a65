// The common base domain (chapter 3.1.1): a triangulation of the feature vertices, embedded on
// both meshes as matching patch layouts. Paths run along mesh edges; edges between two path
// vertices that are not path edges are split first (Steiner vertices), so a patch's free
// vertices stay connected and every sector of a feature can be left.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "offline/crossparam/refinable_mesh.h"

namespace boneless::crossparam {

struct LayoutOptions {
  // A candidate path longer than swirl_ratio times the unconstrained shortest distance between
  // its two features (on either mesh) winds around other paths: it is taken only when no other
  // candidate is left.
  double swirl_ratio = 3.0;
  // Candidates cost the sum of their two lengths (each over sqrt(area) of its mesh) plus this
  // weight times the difference of the two.
  double mismatch_weight = 0.0;
};

struct LayoutEdge {
  std::uint32_t a = 0, b = 0;                       // feature indices
  std::array<std::vector<std::uint32_t>, 2> path;  // per mesh: vertices from feature a to b
};

struct Layout {
  std::vector<LayoutEdge> edges;
  // Base triangles (feature indices), counter-clockwise seen from outside; edge k of triangle t
  // (triangle_edges[t][k]) joins its corners k and k+1.
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<std::array<std::uint32_t, 3>> triangle_edges;
  // Per mesh, per refined vertex: the base triangle whose interior holds it, kInvalidIndex for
  // vertices on paths and features.
  std::array<std::vector<std::uint32_t>, 2> patch_of;
  std::size_t swirl_fallbacks = 0;  // paths accepted although they failed the swirl test
};

// Builds the layout on both meshes, splitting edges of `meshes` as needed. feature_vertices[s]
// holds the vertex of each feature on mesh s (same order on both, at least 4, distinct).
// `names` name the two meshes in errors. Throws InputError naming the feature pair when no
// legal pair of paths can be traced.
Layout build_layout(std::array<RefinableMesh*, 2> meshes, std::array<std::span<const std::uint32_t>, 2> feature_vertices,
                    const LayoutOptions& options, const std::array<std::string, 2>& names);

}  // namespace boneless::crossparam
