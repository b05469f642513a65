// An incremental 3D convex hull (beneath-beyond insertion) with an undo journal. The
// segmentation of chapter 7 grows a part one region at a time and asks, for every candidate,
// what the part's hull and convexity error would become: the journal lets a candidate be
// inserted, measured and taken back without copying the hull. Written here rather than taken
// from Qhull because Qhull builds hulls from scratch: it has no cheap "insert one point, tell
// me which facets died, undo" step, which is what the growing loop does millions of times.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/types.h"

namespace boneless::shuffler {

class ConvexHull {
 public:
  struct Face {
    std::uint32_t v[3];   // point indices, counter-clockwise seen from outside
    std::uint32_t nb[3];  // face across edge (v[k], v[k+1])
    Vec3d normal;         // unit outward normal
    double offset = 0;    // normal . x = offset on the face's plane
    double area = 0;      // triangle area
    double volume = 0;    // signed volume of the tetrahedron (points()[0], v0, v1, v2)
    bool alive = true;
  };

  // `skip_tolerance`: a point no farther than this above every face is not inserted (an
  // epsilon-hull; pass ~1e-9 of the model's diagonal for an exact hull). `plane_tolerance`:
  // once a point is inserted, the faces it lies above by more than this are replaced (default:
  // 1e-4 of skip_tolerance), which keeps the removed region's horizon one simple loop.
  explicit ConvexHull(double skip_tolerance = 1e-9, double plane_tolerance = -1)
      : eps_(skip_tolerance), plane_eps_(plane_tolerance >= 0 ? plane_tolerance : 1e-4 * skip_tolerance) {}

  // Starts the hull as the tetrahedron a, b, c, d. Returns false (and leaves the hull empty)
  // when the four points are coplanar within the tolerance.
  bool init_tetrahedron(const Vec3d& a, const Vec3d& b, const Vec3d& c, const Vec3d& d);

  // Hull of a point set: an initial tetrahedron from extreme points, then every other point
  // inserted. Returns false (hull left empty) when all points are coplanar within tolerance.
  bool build(std::span<const Vec3d> points);

  // Inserts p. Returns true when the hull grew; false when p was inside (or on) it. The faces
  // it removed are in last_removed(), the ones it made are [last_first_new(), faces().size()).
  bool insert(const Vec3d& p);

  // Journal: after begin_tentative(), every change is recorded until rollback() undoes them
  // all (the hull is then exactly as before) or commit() keeps them. Not nested.
  void begin_tentative();
  void rollback();
  void commit();
  bool tentative() const { return journaling_; }

  bool empty() const { return alive_count_ == 0; }
  const std::vector<Face>& faces() const { return faces_; }
  const std::vector<Vec3d>& points() const { return points_; }
  const std::vector<std::uint32_t>& last_removed() const { return removed_; }
  std::uint32_t last_first_new() const { return first_new_; }
  std::size_t alive_count() const { return alive_count_; }

  // Largest signed distance of p above any face plane (<= tolerance: p is inside).
  double max_plane_distance(const Vec3d& p) const;

  // Distance from c (inside the hull) along unit direction dir to the hull's boundary,
  // over all alive faces, or only over `faces` when given (the new faces of an insertion).
  // Writes the face it leaves through into *exit_face; 0 (and kInvalidIndex) when c lies on
  // or outside the boundary in that direction.
  double exit_distance(const Vec3d& c, const Vec3d& dir, std::uint32_t* exit_face) const;
  double exit_distance(const Vec3d& c, const Vec3d& dir, std::uint32_t first_face, std::uint32_t end_face,
                       std::uint32_t* exit_face) const;

  // Surface area and volume, kept up to date by every insertion (O(1)).
  double area() const { return area_total_; }
  double volume() const { return volume_total_; }
  Vec3d centroid() const;  // volume centroid (vertex mean when the volume is ~0)

  // Indices (into points()) of the points on alive faces.
  std::vector<std::uint32_t> vertex_indices() const;

  // Drops dead faces when there are many and no journal is open. Returns the map old face
  // index -> new index (kInvalidIndex for dropped) or an empty vector when nothing moved.
  std::vector<std::uint32_t> compact();

 private:
  std::uint32_t add_face(std::uint32_t a, std::uint32_t b, std::uint32_t c);
  void kill(std::uint32_t f);
  void set_neighbour(std::uint32_t f, int slot, std::uint32_t g);

  double eps_, plane_eps_;
  std::vector<Vec3d> points_;
  std::vector<Face> faces_;
  // Plane of each face (normal, offset) for the scans; a dead face has normal 0, offset +inf,
  // so it is never visible and never an exit.
  std::vector<Eigen::Vector4d> planes_;
  std::size_t alive_count_ = 0;
  double area_total_ = 0, volume_total_ = 0;
  std::vector<std::uint32_t> removed_;
  std::uint32_t first_new_ = 0;

  // Journal.
  struct NeighbourChange {
    std::uint32_t face;
    int slot;
    std::uint32_t old;
  };
  bool journaling_ = false;
  std::size_t j_points_ = 0, j_faces_ = 0, j_alive_ = 0;
  double j_area_ = 0, j_volume_ = 0;
  std::vector<std::uint32_t> j_killed_;
  std::vector<NeighbourChange> j_neighbours_;
  // Scratch.
  std::vector<std::uint32_t> stack_, visible_;
  std::vector<std::uint8_t> mark_;
};

}  // namespace boneless::shuffler
