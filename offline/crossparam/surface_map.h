// Points of one mesh located through the base domain on the other (chapter 3.1.2: "by mapping
// each triangle in B_s to the matching triangle in B_t we obtain the cross-parameterization").
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "offline/crossparam/base_domain.h"
#include "offline/crossparam/refinable_mesh.h"

namespace boneless::crossparam {

// A point on an input mesh: its input triangle and barycentric weights on that triangle's corners.
struct MeshPoint {
  std::uint32_t tri = kInvalidIndex;
  Vec3d w = Vec3d::Zero();
};

// One mesh's map onto the base domain, searchable both ways.
class BaseMap {
 public:
  // `mesh` is the refined mesh, `loc` every refined vertex's base location (a valid map).
  // `input_triangles` are the mesh's triangles before refinement. All references must outlive
  // the map.
  BaseMap(const RefinableMesh& mesh, std::span<const Tri> input_triangles, const std::vector<BaseLoc>& loc,
          const BaseMesh& base, const std::vector<Chart>& charts);

  // Base location of a point of an input triangle.
  BaseLoc to_base(const MeshPoint& p) const;
  // The input-mesh point whose base location is p (the nearest one if p falls in a crack of
  // rounding).
  MeshPoint from_base(const BaseLoc& p) const;
  // Position of an input-mesh point.
  Vec3d position(const MeshPoint& p) const;
  // An input-mesh point at input vertex v.
  MeshPoint at_vertex(std::uint32_t v) const;

  // Per refined triangle: signed area in its chart (the triangle's image on the base domain)
  // and the ratio sigma_max / sigma_min of the map from the 3D triangle to its image.
  std::size_t flipped() const { return flipped_; }
  std::size_t degenerate() const { return degenerate_; }
  double distortion_mean() const { return distortion_mean_; }
  double distortion_max() const { return distortion_max_; }
  // Base triangle containing the image of the centroid of each input triangle.
  std::vector<std::uint32_t> input_face_patches() const;

 private:
  struct Entry {
    std::uint32_t face;           // refined face
    std::array<Vec2d, 3> corner;  // its image in the base triangle's canonical frame
  };
  struct Grid {
    int size = 1;
    std::vector<std::vector<std::uint32_t>> cells;  // entry indices
    std::vector<Entry> entries;
  };
  MeshPoint to_input(std::uint32_t face, const Vec3d& w) const;

  const RefinableMesh* mesh_;
  const std::vector<BaseLoc>* loc_;
  const BaseMesh* base_;
  const std::vector<Chart>* charts_;
  std::vector<std::uint32_t> face_center_;         // chart centre of each refined face
  std::vector<std::array<Vec2d, 3>> face_chart_;  // its corners in that chart
  std::vector<std::vector<std::uint32_t>> input_children_;  // refined faces per input face
  std::vector<std::uint32_t> vertex_face_;        // an input face at each input vertex
  std::span<const Tri> input_tris_;
  std::vector<Grid> grids_;                        // per base triangle
  std::size_t flipped_ = 0, degenerate_ = 0;
  double distortion_mean_ = 0, distortion_max_ = 0;
};

// Barycentric weights of point q with respect to the 3D triangle (a, b, c), from the projection
// onto its plane.
Vec3d barycentric3(const Vec3d& q, const Vec3d& a, const Vec3d& b, const Vec3d& c);

}  // namespace boneless::crossparam
