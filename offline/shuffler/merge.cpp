// Chapter 7 merging of grown parts: a union of two adjacent parts is measured with eq. 7.1 on
// the hull of their two hulls' vertices (the hull of a union is the hull of the hulls), with
// one area-weighted sample per unit; the pair with the smallest error under the bound merges
// first. Then parts under the area floor go to their longest-boundary neighbour.
#include "offline/shuffler/merge.h"

#include <algorithm>
#include <map>
#include <numeric>

#include "offline/shuffler/convex_hull.h"

namespace boneless::shuffler {
namespace {

struct Sample {
  Vec3d c, n;
  double a;
};

struct Part {
  std::vector<std::uint32_t> units;
  std::vector<Vec3d> hull_points;
  double area = 0;
  bool alive = true;
};

std::vector<Vec3d> hull_points_of(const std::vector<Vec3d>& pts, double tol) {
  ConvexHull h(tol);
  if (!h.build(pts)) return pts;
  std::vector<Vec3d> out;
  for (std::uint32_t i : h.vertex_indices()) out.push_back(h.points()[i]);
  return out;
}

}  // namespace

std::vector<std::uint32_t> merge_parts(const FaceGraph& g, const Units& units,
                                       const std::vector<std::uint32_t>& unit_part, std::size_t part_count,
                                       double merge_dmax, double min_area_fraction, ThreadPool* pool) {
  const std::size_t nu = units.size();
  const double diag = g.diagonal > 0 ? g.diagonal : 1.0;
  const double tol = 1e-7 * diag;
  std::vector<Sample> samples(nu);
  double total_area = 0;
  for (std::uint32_t u = 0; u < nu; ++u) {
    Sample s{Vec3d::Zero(), Vec3d::Zero(), 0};
    for (std::uint32_t f : units.faces[u]) {
      double a = g.samples.area[f];
      s.c += a * g.samples.centroid[f];
      s.n += a * g.samples.normal[f];
      s.a += a;
    }
    if (s.a > 0) s.c /= s.a;
    else s.c = g.samples.centroid[units.faces[u].front()];
    double len = s.n.norm();
    s.n = len > 0 ? Vec3d(s.n / len) : Vec3d::Zero();
    samples[u] = s;
    total_area += s.a;
  }
  std::vector<std::uint32_t> label = unit_part;
  std::vector<Part> parts(part_count);
  for (std::uint32_t u = 0; u < nu; ++u) {
    parts[label[u]].units.push_back(u);
    parts[label[u]].area += samples[u].a;
  }
  auto rebuild_hull = [&](Part& p) {
    std::vector<Vec3d> pts;
    for (std::uint32_t u : p.units) pts.insert(pts.end(), units.points[u].begin(), units.points[u].end());
    p.hull_points = hull_points_of(pts, tol);
  };
  if (pool)
    pool->parallel_for(parts.size(), 1, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) rebuild_hull(parts[i]);
    });
  else
    for (Part& p : parts) rebuild_hull(p);

  // Shared boundary length between parts, from the triangle edges.
  auto boundary = [&]() {
    std::map<std::pair<std::uint32_t, std::uint32_t>, double> shared;
    for (std::uint32_t f = 0; f < g.face_count; ++f)
      for (int k = 0; k < 3; ++k) {
        std::uint32_t h = g.neighbour[3 * f + k];
        if (h == kInvalidIndex || h < f) continue;
        std::uint32_t a = label[units.unit_of_face[f]], b = label[units.unit_of_face[h]];
        if (a == b) continue;
        shared[{std::min(a, b), std::max(a, b)}] += g.edge_length[3 * f + k];
      }
    return shared;
  };
  auto union_error = [&](const Part& a, const Part& b) {
    std::vector<Vec3d> pts = a.hull_points;
    pts.insert(pts.end(), b.hull_points.begin(), b.hull_points.end());
    ConvexHull h(tol);
    if (!h.build(pts)) return 0.0;
    double sum = 0, area = 0;
    for (const Part* p : {&a, &b})
      for (std::uint32_t u : p->units) {
        sum += h.exit_distance(samples[u].c, samples[u].n, nullptr) * samples[u].a;
        area += samples[u].a;
      }
    return area > 0 ? sum / area / diag : 0.0;
  };
  auto merge_into = [&](std::uint32_t keep, std::uint32_t gone) {
    for (std::uint32_t u : parts[gone].units) label[u] = keep;
    parts[keep].units.insert(parts[keep].units.end(), parts[gone].units.begin(), parts[gone].units.end());
    parts[keep].area += parts[gone].area;
    std::vector<Vec3d> pts = parts[keep].hull_points;
    pts.insert(pts.end(), parts[gone].hull_points.begin(), parts[gone].hull_points.end());
    parts[keep].hull_points = hull_points_of(pts, tol);
    parts[gone] = Part{};
    parts[gone].alive = false;
  };

  // Convex merging, smallest union error first; errors are cached per pair and recomputed only
  // for pairs that touch a merged part.
  if (merge_dmax > 0) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, double> error;
    for (;;) {
      auto shared = boundary();
      std::vector<std::pair<std::uint32_t, std::uint32_t>> todo;
      for (auto& [key, len] : shared)
        if (!error.count(key)) todo.push_back(key);
      std::vector<double> values(todo.size());
      auto run = [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) values[i] = union_error(parts[todo[i].first], parts[todo[i].second]);
      };
      if (pool) pool->parallel_for(todo.size(), 1, run);
      else run(0, todo.size());
      for (std::size_t i = 0; i < todo.size(); ++i) error[todo[i]] = values[i];
      double best = merge_dmax;
      std::pair<std::uint32_t, std::uint32_t> pick{kInvalidIndex, kInvalidIndex};
      for (auto& [key, len] : shared)
        if (error[key] <= best) best = error[key], pick = key;
      if (pick.first == kInvalidIndex) break;
      merge_into(pick.first, pick.second);
      for (auto it = error.begin(); it != error.end();)
        if (it->first.first == pick.first || it->first.second == pick.first || it->first.first == pick.second ||
            it->first.second == pick.second)
          it = error.erase(it);
        else
          ++it;
    }
  }
  // Absorb parts below the area floor, smallest first.
  for (;;) {
    std::uint32_t small = kInvalidIndex;
    for (std::uint32_t p = 0; p < parts.size(); ++p)
      if (parts[p].alive && parts[p].area < min_area_fraction * total_area &&
          (small == kInvalidIndex || parts[p].area < parts[small].area))
        small = p;
    if (small == kInvalidIndex) break;
    auto shared = boundary();
    std::uint32_t into = kInvalidIndex;
    double longest = -1;
    for (auto& [key, len] : shared) {
      if (key.first != small && key.second != small) continue;
      std::uint32_t other = key.first == small ? key.second : key.first;
      if (len > longest) longest = len, into = other;
    }
    if (into == kInvalidIndex) {
      parts[small].area = total_area;  // an isolated component: keep it as it is
      continue;
    }
    merge_into(into, small);
  }
  std::vector<std::int32_t> remap(parts.size(), -1);
  std::vector<std::uint32_t> out(nu);
  std::uint32_t count = 0;
  for (std::uint32_t u = 0; u < nu; ++u) {
    auto& r = remap[label[u]];
    if (r < 0) r = static_cast<std::int32_t>(count++);
    out[u] = static_cast<std::uint32_t>(r);
  }
  return out;
}

}  // namespace boneless::shuffler
