// The growing part of the chapter-7 segmentation (section 7.1.1, "Part formation", stage 3):
// convexity error eq. 7.1 kept as a running area-weighted sum, cost eq. 7.2.
#include "offline/shuffler/growing_part.h"

#include <cmath>

namespace boneless::shuffler {

double compactness(double hull_area, double hull_volume) {
  if (!(hull_area > 0) || !(hull_volume > 0)) return 1e6;
  double c = hull_area / std::pow(hull_volume, 2.0 / 3.0);
  return std::min(c, 1e6);
}

double part_cost(double error, double comp, double alpha) { return (1.0 + error) * std::pow(1.0 + comp, alpha); }

GrowingPart::GrowingPart(std::int32_t id, const FaceSamples& samples, SharedFaceState& state, double tolerance,
                         double scale, double alpha)
    : id_(id), samples_(samples), state_(state), scale_(scale > 0 ? scale : 1.0), alpha_(alpha), hull_(tolerance) {}

double GrowingPart::cost() const { return part_cost(error(), compactness(hull_.area(), hull_.volume()), alpha_); }

bool GrowingPart::seed(const Vec3d (&corners)[3], const Vec3d& apex, std::span<const std::uint32_t> faces,
                       std::span<const Vec3d> points) {
  for (std::uint32_t t : faces_)
    if (state_.part[t] == id_) state_.part[t] = -1;
  faces_.clear();
  owners_.clear();
  sum_ = area_ = 0;
  tentative_ = false;
  Vec3d n = (corners[1] - corners[0]).cross(corners[2] - corners[0]);
  double len = n.norm();
  Vec3d c = (corners[0] + corners[1] + corners[2]) / 3.0;
  bool ok = hull_.init_tetrahedron(corners[0], corners[1], corners[2], apex);
  if (!ok && len > 0) {
    double edge = std::max({(corners[1] - corners[0]).norm(), (corners[2] - corners[1]).norm(),
                            (corners[0] - corners[2]).norm()});
    ok = hull_.init_tetrahedron(corners[0], corners[1], corners[2], c - n / len * edge);
  }
  if (!ok) return false;
  owners_.resize(hull_.faces().size());
  add_points(points);
  for (std::uint32_t t : faces) {
    std::uint32_t e;
    double d = hull_.exit_distance(samples_.centroid[t], samples_.normal[t], &e);
    assign(t, d, e);
  }
  maybe_compact();
  return true;
}

void GrowingPart::assign(std::uint32_t t, double d, std::uint32_t e) {
  state_.part[t] = id_;
  state_.dist[t] = d;
  state_.exit[t] = e;
  if (e != kInvalidIndex) {
    if (tentative_ && e < owners_.size() && e < j_owner_limit_) j_owner_appends_.push_back(e);
    owners_[e].push_back(t);
  }
  faces_.push_back(t);
  sum_ += d * samples_.area[t];
  area_ += samples_.area[t];
}

void GrowingPart::add_points(std::span<const Vec3d> points) {
  for (const Vec3d& p : points) {
    if (!hull_.insert(p)) continue;
    owners_.resize(hull_.faces().size());
    std::uint32_t first = hull_.last_first_new(), end = static_cast<std::uint32_t>(hull_.faces().size());
    for (std::uint32_t r : hull_.last_removed()) {
      for (std::uint32_t t : owners_[r]) {
        if (state_.part[t] != id_ || state_.exit[t] != r) continue;
        std::uint32_t e;
        double d = hull_.exit_distance(samples_.centroid[t], samples_.normal[t], first, end, &e);
        if (e == kInvalidIndex) d = hull_.exit_distance(samples_.centroid[t], samples_.normal[t], &e);
        if (tentative_) j_changes_.push_back({t, state_.dist[t], state_.exit[t]});
        sum_ += (d - state_.dist[t]) * samples_.area[t];
        state_.dist[t] = d;
        state_.exit[t] = e;
        if (e != kInvalidIndex) owners_[e].push_back(t);
      }
    }
  }
}

GrowingPart::Evaluation GrowingPart::try_add(std::span<const std::uint32_t> faces, std::span<const Vec3d> points) {
  tentative_ = true;
  j_changes_.clear();
  j_owner_appends_.clear();
  j_faces_ = faces_.size();
  j_sum_ = sum_;
  j_area_ = area_;
  hull_.begin_tentative();
  j_owner_limit_ = hull_.faces().size();
  add_points(points);
  for (std::uint32_t t : faces) {
    std::uint32_t e;
    double d = hull_.exit_distance(samples_.centroid[t], samples_.normal[t], &e);
    assign(t, d, e);
  }
  Evaluation ev;
  ev.error = error();
  ev.cost = cost();
  return ev;
}

void GrowingPart::commit() {
  hull_.commit();
  tentative_ = false;
  maybe_compact();
}

void GrowingPart::rollback() {
  if (!tentative_) return;
  hull_.rollback();
  owners_.resize(hull_.faces().size());
  for (auto it = j_owner_appends_.rbegin(); it != j_owner_appends_.rend(); ++it) owners_[*it].pop_back();
  for (auto it = j_changes_.rbegin(); it != j_changes_.rend(); ++it) {
    state_.dist[it->face] = it->dist;
    state_.exit[it->face] = it->exit;
  }
  for (std::size_t i = j_faces_; i < faces_.size(); ++i) state_.part[faces_[i]] = -1;
  faces_.resize(j_faces_);
  sum_ = j_sum_;
  area_ = j_area_;
  tentative_ = false;
}

void GrowingPart::maybe_compact() {
  std::vector<std::uint32_t> remap = hull_.compact();
  if (remap.empty()) return;
  std::vector<std::vector<std::uint32_t>> kept(hull_.faces().size());
  for (std::uint32_t f = 0; f < remap.size() && f < owners_.size(); ++f) {
    if (remap[f] == kInvalidIndex) continue;
    auto& dst = kept[remap[f]];
    for (std::uint32_t t : owners_[f])
      if (state_.part[t] == id_ && state_.exit[t] == f) dst.push_back(t);
  }
  owners_ = std::move(kept);
  for (std::uint32_t t : faces_) {
    std::uint32_t e = state_.exit[t];
    if (e == kInvalidIndex) continue;
    if (e < remap.size() && remap[e] != kInvalidIndex) {
      state_.exit[t] = remap[e];
    } else {
      std::uint32_t ne;
      double d = hull_.exit_distance(samples_.centroid[t], samples_.normal[t], &ne);
      sum_ += (d - state_.dist[t]) * samples_.area[t];
      state_.dist[t] = d;
      state_.exit[t] = ne;
      if (ne != kInvalidIndex) owners_[ne].push_back(t);
    }
  }
}

}  // namespace boneless::shuffler
