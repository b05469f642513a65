// Distances between surfaces, for checking compatible meshes against their originals: the
// largest distance from sample points of one surface (vertices, edge midpoints, triangle
// centroids) to the other triangle mesh, found through a uniform grid of triangle boxes.
#pragma once

#include <span>
#include <vector>

#include "core/mesh.h"

namespace boneless::crossparam {

// Closest distance from p to the triangle (a, b, c).
double point_triangle_distance(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c);

class TriangleGrid {
 public:
  explicit TriangleGrid(const Mesh& mesh);
  // Distance from p to the mesh's surface (exact: rings of cells are searched until no closer
  // triangle can exist).
  double distance(const Vec3f& p) const;

 private:
  const Mesh* mesh_;
  BoundingBox box_;
  int n_[3] = {1, 1, 1};
  float cell_ = 1;
  std::vector<std::vector<std::uint32_t>> cells_;
};

// Largest distance from the samples of `from` (vertices, edge midpoints, centroids) to `to`.
double directed_hausdorff(const Mesh& from, const Mesh& to);
// max of both directions.
double hausdorff(const Mesh& x, const Mesh& y);

}  // namespace boneless::crossparam
