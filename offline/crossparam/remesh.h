// Compatible remeshing (chapter 3.1.3): A's connectivity carried onto B through the
// cross-parameterization (M_st), then refined by edge splits, on both meshes at once, where
// M_st misses B's geometry.
#pragma once

#include <span>
#include <vector>

#include "core/mesh.h"
#include "offline/crossparam/surface_map.h"

namespace boneless::crossparam {

struct RemeshOptions {
  double tolerance = 0.004;  // fraction of B's bounding-box diagonal
  int rounds = 20;
};

struct CompatibleMeshes {
  Mesh a, b;                 // same triangles; a's vertices on A, b's on B
  std::size_t splits = 0;
  double error = 0;          // largest estimated distance between b and B / B's diagonal
  double min_angle[2] = {0, 0};  // degrees, of a and of b
};

// `to_b[v]` is where input vertex v of A lands on B; `from_b[u]` where vertex u of B lands on A.
// The error of a round is the larger of (chapter's e(v)) the distance from each vertex of B to
// where M_st puts the same point, and the distance between the midpoint of each M_st edge and
// the image of the A edge's midpoint on B. An edge whose chord is over tolerance is split, a
// triangle holding a B vertex over tolerance loses its longest edge; both by longest-edge
// bisection (the neighbour's longest edge first), which keeps angles from shrinking.
CompatibleMeshes compatible_remesh(const Mesh& a, const Mesh& b, const BaseMap& map_a, const BaseMap& map_b,
                                   std::span<const MeshPoint> to_b, std::span<const MeshPoint> from_b,
                                   const RemeshOptions& options);

// Smallest interior angle of any triangle, in degrees (180 for no triangles).
double min_angle_degrees(std::span<const Vec3f> positions, std::span<const Tri> triangles);

}  // namespace boneless::crossparam
