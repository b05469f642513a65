// Chapter 7, eq. 7.1 (convexity error of a part against its convex hull), from scratch.
#include "offline/shuffler/convexity.h"

#include <Eigen/Geometry>
#include <algorithm>

#include "offline/shuffler/convex_hull.h"

namespace boneless::shuffler {

PartConvexity convexity_error(std::span<const Vec3f> positions, std::span<const Tri> triangles,
                              std::span<const std::uint32_t> faces) {
  PartConvexity out;
  if (faces.empty()) return out;
  std::vector<Vec3d> pts;
  pts.reserve(3 * faces.size());
  BoundingBox box;
  for (std::uint32_t f : faces)
    for (int k = 0; k < 3; ++k) {
      pts.push_back(positions[triangles[f][k]].cast<double>());
      box.extend(positions[triangles[f][k]]);
    }
  std::sort(pts.begin(), pts.end(), [](const Vec3d& a, const Vec3d& b) {
    return a.x() != b.x() ? a.x() < b.x() : a.y() != b.y() ? a.y() < b.y() : a.z() < b.z();
  });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  ConvexHull hull(1e-9 * std::max(1e-30, static_cast<double>(box.diagonal())));
  if (!hull.build(pts)) return out;
  out.hull_area = hull.area();
  out.hull_volume = hull.volume();
  double sum = 0, area = 0;
  for (std::uint32_t f : faces) {
    Vec3d a = positions[triangles[f][0]].cast<double>(), b = positions[triangles[f][1]].cast<double>(),
          c = positions[triangles[f][2]].cast<double>();
    Vec3d n = (b - a).cross(c - a);
    double len = n.norm();
    if (!(len > 0)) continue;
    double d = hull.exit_distance((a + b + c) / 3.0, n / len, nullptr);
    sum += d * 0.5 * len;
    area += 0.5 * len;
    out.max_distance = std::max(out.max_distance, d);
  }
  out.error = area > 0 ? sum / area : 0.0;
  return out;
}

std::vector<PartConvexity> convexity_errors(std::span<const Vec3f> positions, std::span<const Tri> triangles,
                                            std::span<const std::uint32_t> labels, std::size_t part_count,
                                            ThreadPool* pool) {
  std::vector<std::vector<std::uint32_t>> members(part_count);
  for (std::uint32_t f = 0; f < labels.size(); ++f)
    if (labels[f] < part_count) members[labels[f]].push_back(f);
  std::vector<PartConvexity> out(part_count);
  auto run = [&](std::size_t begin, std::size_t end) {
    for (std::size_t p = begin; p < end; ++p) out[p] = convexity_error(positions, triangles, members[p]);
  };
  if (pool)
    pool->parallel_for(part_count, 1, run);
  else
    run(0, part_count);
  return out;
}

}  // namespace boneless::shuffler
