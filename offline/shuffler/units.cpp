// Patches the chapter-7 growing loop adds one at a time (see units.h for why).
#include "offline/shuffler/units.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace boneless::shuffler {
namespace {
constexpr std::size_t kMaxUnitPoints = 10;
}  // namespace

Units build_units(std::span<const Vec3f> positions, std::span<const Tri> triangles, const FaceGraph& g,
                  std::size_t max_units) {
  const std::size_t n = g.face_count;
  Units u;
  u.unit_of_face.assign(n, kInvalidIndex);
  std::size_t target = std::max<std::size_t>(1, (n + std::max<std::size_t>(max_units, 1) - 1) / std::max<std::size_t>(max_units, 1));
  const double cos_limit = std::cos(30.0 * 3.14159265358979 / 180.0);
  std::vector<std::uint32_t> queue;
  for (std::uint32_t s = 0; s < n; ++s) {
    if (u.unit_of_face[s] != kInvalidIndex) continue;
    auto id = static_cast<std::uint32_t>(u.faces.size());
    u.faces.emplace_back();
    auto& members = u.faces.back();
    queue.assign(1, s);
    u.unit_of_face[s] = id;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      std::uint32_t f = queue[head];
      members.push_back(f);
      if (members.size() + (queue.size() - head - 1) >= target) continue;
      for (int k = 0; k < 3; ++k) {
        std::uint32_t h = g.neighbour[3 * f + k];
        if (h == kInvalidIndex || u.unit_of_face[h] != kInvalidIndex) continue;
        if (members.size() + (queue.size() - head - 1) >= target) break;
        const Vec3d& nf = g.samples.normal[f];
        bool concave = (g.samples.centroid[h] - g.samples.centroid[f]).dot(nf) > 0;
        if (concave && nf.dot(g.samples.normal[h]) < cos_limit) continue;
        u.unit_of_face[h] = id;
        queue.push_back(h);
      }
    }
  }
  const std::size_t m = u.faces.size();
  u.points.resize(m);
  u.neighbours.resize(m);
  std::vector<std::uint32_t> seen(positions.size(), kInvalidIndex);
  std::vector<Vec3d> corners;
  for (std::uint32_t id = 0; id < m; ++id) {
    corners.clear();
    Vec3d normal = Vec3d::Zero();
    for (std::uint32_t f : u.faces[id]) {
      normal += g.samples.area[f] * g.samples.normal[f];
      for (int k = 0; k < 3; ++k) {
        std::uint32_t v = triangles[f][k];
        if (seen[v] != id) {
          seen[v] = id;
          corners.push_back(positions[v].cast<double>());
        }
        std::uint32_t h = g.neighbour[3 * f + k];
        if (h != kInvalidIndex && u.unit_of_face[h] != id) u.neighbours[id].push_back(u.unit_of_face[h]);
      }
    }
    // A unit's hull is carried by its extreme corners: keep those along 10 directions (tangent
    // plane octants and both normal directions), which bounds the points per unit.
    if (corners.size() <= kMaxUnitPoints) {
      u.points[id] = corners;
    } else {
      Vec3d n = normal.norm() > 0 ? Vec3d(normal.normalized()) : Vec3d::UnitZ();
      Vec3d t1 = n.unitOrthogonal(), t2 = n.cross(t1);
      const Vec3d dirs[10] = {t1, -t1, t2, -t2, t1 + t2, -t1 - t2, t1 - t2, t2 - t1, n, -n};
      std::vector<std::size_t> pick;
      for (const Vec3d& d : dirs) {
        std::size_t best = 0;
        for (std::size_t i = 1; i < corners.size(); ++i)
          if (corners[i].dot(d) > corners[best].dot(d)) best = i;
        if (std::find(pick.begin(), pick.end(), best) == pick.end()) pick.push_back(best);
      }
      for (std::size_t i : pick) u.points[id].push_back(corners[i]);
    }
    auto& nb = u.neighbours[id];
    std::sort(nb.begin(), nb.end());
    nb.erase(std::unique(nb.begin(), nb.end()), nb.end());
  }
  return u;
}

}  // namespace boneless::shuffler
