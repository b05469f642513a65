// The template's silhouette seen from a camera (dissertation chapter 8, 8.1.2: the hidden states
// of the correspondence are silhouette vertices): silhouette edges (one front-facing and one
// back-facing triangle, or a front-facing boundary edge), the ones a depth test finds visible,
// and those joined into chains of vertices.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/halfedge.h"
#include "core/types.h"
#include "offline/contours/camera.h"
#include "offline/contours/contours_io.h"

namespace boneless::contours {

// A CPU z-buffer at the camera's resolution: view depth of the nearest triangle at each pixel
// centre, +infinity where none covers it.
struct DepthBuffer {
  int width = 0, height = 0;
  std::vector<float> depth;  // row-major, top row first
  std::vector<std::uint32_t> triangle;  // the nearest triangle per pixel, kInvalidIndex for none
  float at(int x, int y) const { return depth[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
};

// Rasterises every triangle whose corners all lie in front of the camera (depth > 0), with
// perspective-correct depth. Triangle ids must index into positions.
DepthBuffer render_depth(std::span<const Vec3d> positions, std::span<const Tri> triangles, const Camera& camera);

struct SilhouetteOptions {
  // An edge point counts as hidden when the z-buffer holds a surface nearer than its own depth
  // by more than this many mean edge lengths (the grazing triangles beside a silhouette edge
  // reach a little in front of it within one pixel).
  double visibility_tolerance = 1.5;
  std::size_t min_chain_vertices = 3;  // shorter chains are dropped
  double merge_px = 2.0;  // silhouette_contours: a point this close to one already traced is left out
};

struct Silhouette {
  std::vector<std::array<std::uint32_t, 2>> edges;  // every visible silhouette edge
  std::vector<std::vector<std::uint32_t>> chains;    // vertex ids along each chain
  std::vector<std::uint8_t> closed;                  // per chain: a loop (last joins first)
  std::vector<std::uint32_t> vertices;               // every vertex of a kept chain, sorted, distinct
  std::vector<std::uint8_t> front_facing;            // per triangle
};

// Extracts the visible silhouette of the mesh (positions, triangles, and their halfedge
// connectivity `mesh`) seen from `camera`. Edges behind the eye or projecting off the image are
// not visible. Chains start at the silhouette graph's ends and, where it branches, go on along
// the edge that turns least in the image; loops become closed chains. Deterministic. An empty
// result means the camera sees no silhouette.
Silhouette extract_silhouette(std::span<const Vec3d> positions, std::span<const Tri> triangles,
                              const HalfedgeMesh& mesh, const Camera& camera, const SilhouetteOptions& options = {});

// The contours a user would trace over a picture of the mesh (what `boneless contours` writes):
// one contour per silhouette chain, its points the projections of the chain's vertices, and
// "vertices" the ids `vertex_ids` gives them (empty: the vertex indices themselves). Chains are
// taken longest first, and points within merge_px of a point already taken are left out (the
// zigzag of a mesh silhouette runs beside itself; a tracing draws it once), which may split a
// chain. Empty when the camera sees no silhouette.
ContourSet silhouette_contours(std::span<const Vec3d> positions, std::span<const Tri> triangles,
                               const HalfedgeMesh& mesh, const Camera& camera, const SilhouetteOptions& options = {},
                               std::span<const std::uint32_t> vertex_ids = {});

// Mean length of the mesh's edges (0 for no triangles).
double mean_edge_length(std::span<const Vec3d> positions, std::span<const Tri> triangles);

// Area-weighted unit vertex normals in double precision (zero on isolated vertices).
std::vector<Vec3d> vertex_normals_d(std::span<const Vec3d> positions, std::span<const Tri> triangles);

}  // namespace boneless::contours
