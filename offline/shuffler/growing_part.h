// One part of the chapter-7 segmentation while it grows: its convex hull, the distance of each
// of its triangles to that hull along the triangle's normal (eq. 7.1's dist(t, C(P))), and the
// sums that give the part's convexity error and cost (eq. 7.2) in O(1). A candidate region is
// tried with try_add(): the hull takes its points, only the triangles whose exit face died are
// re-measured (against the new faces alone, since a ray leaving through a kept face still
// leaves there), and rollback() restores everything exactly.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/types.h"
#include "offline/shuffler/convex_hull.h"

namespace boneless::shuffler {

// Per-triangle geometry the growing needs, shared by all parts of one mesh.
struct FaceSamples {
  std::vector<Vec3d> centroid;
  std::vector<Vec3d> normal;  // unit outward normal (zero for a degenerate triangle)
  std::vector<double> area;
};

// State shared by every part of one mesh: which part owns each triangle and, for owned
// triangles, its distance to the owner's hull and the hull face its normal ray leaves by.
struct SharedFaceState {
  std::vector<std::int32_t> part;       // -1 = unassigned
  std::vector<double> dist;
  std::vector<std::uint32_t> exit;
};

class GrowingPart {
 public:
  // `tolerance`: the hull's coplanarity tolerance (absolute). `scale`: lengths are divided by it
  // (the mesh's bounding-box diagonal) so errors are scale-free.
  GrowingPart(std::int32_t id, const FaceSamples& samples, SharedFaceState& state, double tolerance, double scale,
              double alpha);

  // Restarts the part from a seed: the hull is the tetrahedron of the seed triangle's corners
  // and `apex`, then the seed region (`faces`, `points`) is added whatever its error. Faces
  // must be unassigned. Returns false when the tetrahedron is degenerate even after the apex
  // is pushed back along the triangle's normal.
  bool seed(const Vec3d (&corners)[3], const Vec3d& apex, std::span<const std::uint32_t> faces,
            std::span<const Vec3d> points);

  struct Evaluation {
    double error = 0;  // eq. 7.1, divided by scale
    double cost = 0;   // eq. 7.2
  };
  // Adds the region tentatively and returns the part's error and cost with it. The caller then
  // calls commit() or rollback() before anything else touches this part.
  Evaluation try_add(std::span<const std::uint32_t> faces, std::span<const Vec3d> points);
  void commit();
  void rollback();

  double error() const { return area_ > 0 ? sum_ / area_ / scale_ : 0.0; }
  double cost() const;
  const ConvexHull& hull() const { return hull_; }
  const std::vector<std::uint32_t>& faces() const { return faces_; }
  std::int32_t id() const { return id_; }

 private:
  void add_points(std::span<const Vec3d> points);
  void assign(std::uint32_t t, double d, std::uint32_t exit);
  void maybe_compact();

  std::int32_t id_;
  const FaceSamples& samples_;
  SharedFaceState& state_;
  double scale_, alpha_;
  ConvexHull hull_;
  std::vector<std::uint32_t> faces_;
  std::vector<std::vector<std::uint32_t>> owners_;  // per hull face: triangles that exit by it (may be stale)
  double sum_ = 0, area_ = 0;

  // Journal of a try_add.
  struct Change {
    std::uint32_t face;
    double dist;
    std::uint32_t exit;
  };
  bool tentative_ = false;
  std::vector<Change> j_changes_;
  std::vector<std::uint32_t> j_owner_appends_;  // hull faces (that existed before) appended to
  std::size_t j_faces_ = 0, j_owner_limit_ = 0;
  double j_sum_ = 0, j_area_ = 0;
};

// Compactness of a hull, area / volume^(2/3) (chapter 7): 4.84 for a sphere, larger for flat
// or thin hulls; a large finite value for a degenerate hull.
double compactness(double hull_area, double hull_volume);

// Eq. 7.2: (1 + dist) * (1 + comp)^alpha.
double part_cost(double error, double compactness, double alpha);

}  // namespace boneless::shuffler
