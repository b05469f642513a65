// Incremental 3D convex hull (beneath-beyond): a point above some face planes removes the
// connected region of faces it sees and cones the region's horizon to itself. The journal
// records kills, neighbour changes and the array lengths so a tentative insertion can be undone
// exactly. Used by the near-convex segmentation of chapter 7 (section 7.1.1).
#include "offline/shuffler/convex_hull.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace boneless::shuffler {
namespace {

Vec3d face_normal(const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  Vec3d n = (b - a).cross(c - a);
  double len = n.norm();
  return len > 0 ? Vec3d(n / len) : Vec3d::Zero();
}

}  // namespace

std::uint32_t ConvexHull::add_face(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  Face f;
  f.v[0] = a;
  f.v[1] = b;
  f.v[2] = c;
  f.nb[0] = f.nb[1] = f.nb[2] = kInvalidIndex;
  f.normal = face_normal(points_[a], points_[b], points_[c]);
  f.offset = f.normal.dot(points_[a]);
  const Vec3d& ref = points_[0];
  f.area = 0.5 * (points_[b] - points_[a]).cross(points_[c] - points_[a]).norm();
  f.volume = (points_[a] - ref).dot((points_[b] - ref).cross(points_[c] - ref)) / 6.0;
  area_total_ += f.area;
  volume_total_ += f.volume;
  faces_.push_back(f);
  planes_.emplace_back(f.normal.x(), f.normal.y(), f.normal.z(), f.offset);
  mark_.push_back(0);
  ++alive_count_;
  return static_cast<std::uint32_t>(faces_.size() - 1);
}

void ConvexHull::kill(std::uint32_t f) {
  faces_[f].alive = false;
  planes_[f] = Eigen::Vector4d(0, 0, 0, std::numeric_limits<double>::infinity());
  --alive_count_;
  area_total_ -= faces_[f].area;
  volume_total_ -= faces_[f].volume;
  if (journaling_) j_killed_.push_back(f);
}

void ConvexHull::set_neighbour(std::uint32_t f, int slot, std::uint32_t g) {
  if (journaling_) j_neighbours_.push_back({f, slot, faces_[f].nb[slot]});
  faces_[f].nb[slot] = g;
}

bool ConvexHull::init_tetrahedron(const Vec3d& a, const Vec3d& b0, const Vec3d& c0, const Vec3d& d) {
  points_.clear();
  faces_.clear();
  planes_.clear();
  mark_.clear();
  alive_count_ = 0;
  area_total_ = volume_total_ = 0;
  Vec3d b = b0, c = c0;
  Vec3d n = (b - a).cross(c - a);
  double len = n.norm();
  if (!(len > 0)) return false;
  double s = n.dot(d - a) / len;
  if (std::abs(s) <= eps_) return false;
  if (s > 0) std::swap(b, c);
  points_ = {a, b, c, d};
  add_face(0, 1, 2);
  add_face(0, 3, 1);
  add_face(1, 3, 2);
  add_face(2, 3, 0);
  // Link each edge (u, v) to the face holding (v, u).
  for (std::uint32_t f = 0; f < 4; ++f)
    for (int k = 0; k < 3; ++k) {
      std::uint32_t u = faces_[f].v[k], v = faces_[f].v[(k + 1) % 3];
      for (std::uint32_t g = 0; g < 4; ++g)
        for (int m = 0; m < 3; ++m)
          if (faces_[g].v[m] == v && faces_[g].v[(m + 1) % 3] == u) faces_[f].nb[k] = g;
    }
  return true;
}

bool ConvexHull::build(std::span<const Vec3d> pts) {
  points_.clear();
  faces_.clear();
  planes_.clear();
  mark_.clear();
  alive_count_ = 0;
  area_total_ = volume_total_ = 0;
  if (pts.size() < 4) return false;
  std::size_t ia = 0, ib = 0;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    if (pts[i].x() < pts[ia].x()) ia = i;
    if (pts[i].x() > pts[ib].x()) ib = i;
  }
  if (ia == ib) {
    for (std::size_t i = 0; i < pts.size(); ++i)
      if ((pts[i] - pts[ia]).squaredNorm() > (pts[ib] - pts[ia]).squaredNorm()) ib = i;
  }
  Vec3d ab = pts[ib] - pts[ia];
  if (!(ab.norm() > eps_)) return false;
  std::size_t ic = ia;
  double best = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    double d = ab.cross(pts[i] - pts[ia]).squaredNorm();
    if (d > best) best = d, ic = i;
  }
  if (ic == ia) return false;
  Vec3d n = face_normal(pts[ia], pts[ib], pts[ic]);
  std::size_t id = ia;
  best = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    double d = std::abs(n.dot(pts[i] - pts[ia]));
    if (d > best) best = d, id = i;
  }
  if (!init_tetrahedron(pts[ia], pts[ib], pts[ic], pts[id])) return false;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i == ia || i == ib || i == ic || i == id) continue;
    insert(pts[i]);
    if (faces_.size() > 4 * alive_count_ + 256) compact();
  }
  return true;
}

double ConvexHull::max_plane_distance(const Vec3d& p) const {
  double best = -std::numeric_limits<double>::infinity();
  for (const Face& f : faces_)
    if (f.alive) best = std::max(best, f.normal.dot(p) - f.offset);
  return best;
}

bool ConvexHull::insert(const Vec3d& p) {
  removed_.clear();
  first_new_ = static_cast<std::uint32_t>(faces_.size());
  if (alive_count_ == 0) return false;
  double best = eps_;
  std::uint32_t start = kInvalidIndex;
  const double px = p.x(), py = p.y(), pz = p.z();
  const Eigen::Vector4d* pl = planes_.data();
  for (std::uint32_t f = 0, n = static_cast<std::uint32_t>(planes_.size()); f < n; ++f) {
    double d = pl[f][0] * px + pl[f][1] * py + pl[f][2] * pz - pl[f][3];
    if (d > best) best = d, start = f;
  }
  if (start == kInvalidIndex) return false;

  // The connected region of faces that see p; mark 1 = visible, 2 = seen, not visible.
  visible_.clear();
  stack_.clear();
  std::vector<std::uint32_t> touched;
  mark_[start] = 1;
  touched.push_back(start);
  stack_.push_back(start);
  while (!stack_.empty()) {
    std::uint32_t f = stack_.back();
    stack_.pop_back();
    visible_.push_back(f);
    for (int k = 0; k < 3; ++k) {
      std::uint32_t g = faces_[f].nb[k];
      if (g == kInvalidIndex || mark_[g] != 0) continue;
      touched.push_back(g);
      if (faces_[g].normal.dot(p) - faces_[g].offset > plane_eps_) {
        mark_[g] = 1;
        stack_.push_back(g);
      } else {
        mark_[g] = 2;
      }
    }
  }
  // Horizon edges: (a, b) of a visible face whose neighbour does not see p.
  struct Edge {
    std::uint32_t a, b, outside, inside;
    int outside_slot;
  };
  std::vector<Edge> horizon;
  for (std::uint32_t f : visible_)
    for (int k = 0; k < 3; ++k) {
      std::uint32_t g = faces_[f].nb[k];
      if (g == kInvalidIndex || mark_[g] == 1) continue;
      int slot = 0;
      while (slot < 3 && faces_[g].nb[slot] != f) ++slot;
      horizon.push_back({faces_[f].v[k], faces_[f].v[(k + 1) % 3], g, f, slot});
    }
  auto reset = [&] {
    for (std::uint32_t f : touched) mark_[f] = 0;
  };
  // The horizon must be one simple loop: every start vertex once, every end a start.
  bool ok = horizon.size() >= 3;
  for (std::size_t i = 0; ok && i < horizon.size(); ++i) {
    if (horizon[i].outside_slot == 3) ok = false;
    int starts = 0, ends = 0;
    for (const Edge& e : horizon) {
      starts += e.a == horizon[i].a;
      ends += e.b == horizon[i].a;
    }
    if (starts != 1 || ends != 1) ok = false;
  }
  if (!ok) {
    reset();
    return false;
  }
  auto pi = static_cast<std::uint32_t>(points_.size());
  points_.push_back(p);
  std::vector<std::uint32_t> made(horizon.size());
  for (std::size_t i = 0; i < horizon.size(); ++i) {
    made[i] = add_face(horizon[i].a, horizon[i].b, pi);
    faces_[made[i]].nb[0] = horizon[i].outside;
    set_neighbour(horizon[i].outside, horizon[i].outside_slot, made[i]);
  }
  for (std::size_t i = 0; i < horizon.size(); ++i) {
    for (std::size_t j = 0; j < horizon.size(); ++j) {
      if (horizon[j].a == horizon[i].b) faces_[made[i]].nb[1] = made[j];
      if (horizon[j].b == horizon[i].a) faces_[made[i]].nb[2] = made[j];
    }
  }
  reset();
  for (std::uint32_t f : visible_) kill(f);
  removed_ = visible_;
  return true;
}

void ConvexHull::begin_tentative() {
  journaling_ = true;
  j_points_ = points_.size();
  j_faces_ = faces_.size();
  j_alive_ = alive_count_;
  j_area_ = area_total_;
  j_volume_ = volume_total_;
  j_killed_.clear();
  j_neighbours_.clear();
}

void ConvexHull::rollback() {
  if (!journaling_) return;
  for (auto it = j_neighbours_.rbegin(); it != j_neighbours_.rend(); ++it) faces_[it->face].nb[it->slot] = it->old;
  for (std::uint32_t f : j_killed_) {
    faces_[f].alive = true;
    planes_[f] = Eigen::Vector4d(faces_[f].normal.x(), faces_[f].normal.y(), faces_[f].normal.z(), faces_[f].offset);
  }
  faces_.resize(j_faces_);
  planes_.resize(j_faces_);
  mark_.resize(j_faces_);
  points_.resize(j_points_);
  alive_count_ = j_alive_;
  area_total_ = j_area_;
  volume_total_ = j_volume_;
  journaling_ = false;
  removed_.clear();
  first_new_ = static_cast<std::uint32_t>(faces_.size());
}

void ConvexHull::commit() { journaling_ = false; }

double ConvexHull::exit_distance(const Vec3d& c, const Vec3d& dir, std::uint32_t* exit_face) const {
  return exit_distance(c, dir, 0, static_cast<std::uint32_t>(faces_.size()), exit_face);
}

double ConvexHull::exit_distance(const Vec3d& c, const Vec3d& dir, std::uint32_t first, std::uint32_t end,
                                 std::uint32_t* exit_face) const {
  double best = std::numeric_limits<double>::infinity();
  std::uint32_t best_face = kInvalidIndex;
  const Eigen::Vector4d* pl = planes_.data();
  for (std::uint32_t f = first; f < end; ++f) {
    double dn = pl[f][0] * dir.x() + pl[f][1] * dir.y() + pl[f][2] * dir.z();
    if (dn <= 1e-12) continue;
    double slack = pl[f][3] - (pl[f][0] * c.x() + pl[f][1] * c.y() + pl[f][2] * c.z());
    double t = slack > 0 ? slack / dn : 0.0;
    if (t * 1.0 < best) best = t, best_face = f;
  }
  if (exit_face) *exit_face = best_face;
  return best_face == kInvalidIndex ? 0.0 : best;
}

Vec3d ConvexHull::centroid() const {
  if (alive_count_ == 0) return Vec3d::Zero();
  const Vec3d& ref = points_[0];
  double vol = 0;
  Vec3d acc = Vec3d::Zero(), mean = Vec3d::Zero();
  std::size_t count = 0;
  for (const Face& f : faces_) {
    if (!f.alive) continue;
    const Vec3d &a = points_[f.v[0]], &b = points_[f.v[1]], &c = points_[f.v[2]];
    double v = (a - ref).dot((b - ref).cross(c - ref)) / 6.0;
    vol += v;
    acc += v * (ref + a + b + c) / 4.0;
    mean += a + b + c;
    count += 3;
  }
  if (std::abs(vol) > 1e-30 && std::abs(vol) > 1e-12 * std::pow(area_total_, 1.5)) return acc / vol;
  return mean / static_cast<double>(count);
}

std::vector<std::uint32_t> ConvexHull::vertex_indices() const {
  std::vector<std::uint8_t> on(points_.size(), 0);
  for (const Face& f : faces_)
    if (f.alive) on[f.v[0]] = on[f.v[1]] = on[f.v[2]] = 1;
  std::vector<std::uint32_t> out;
  for (std::uint32_t i = 0; i < on.size(); ++i)
    if (on[i]) out.push_back(i);
  return out;
}

std::vector<std::uint32_t> ConvexHull::compact() {
  if (journaling_ || faces_.size() <= 2 * alive_count_ + 64) return {};
  std::vector<std::uint32_t> remap(faces_.size(), kInvalidIndex);
  std::vector<Face> kept;
  kept.reserve(alive_count_);
  for (std::uint32_t f = 0; f < faces_.size(); ++f)
    if (faces_[f].alive) {
      remap[f] = static_cast<std::uint32_t>(kept.size());
      kept.push_back(faces_[f]);
    }
  for (Face& f : kept)
    for (auto& g : f.nb) g = g == kInvalidIndex ? kInvalidIndex : remap[g];
  faces_ = std::move(kept);
  planes_.clear();
  for (const Face& f : faces_) planes_.emplace_back(f.normal.x(), f.normal.y(), f.normal.z(), f.offset);
  mark_.assign(faces_.size(), 0);
  first_new_ = static_cast<std::uint32_t>(faces_.size());
  removed_.clear();
  return remap;
}

}  // namespace boneless::shuffler
