// Local fold count for deformed meshes (the accuracy harness's "folds" column, issue 6's "no
// flipped triangles"): each triangle is inverted when most of the triangles around it that agreed
// with its orientation at rest point against it now. Why not a per-triangle rotation fit: see
// fold_count.h.
#include "eval/fold_count.h"

#include <algorithm>

#include "core/error.h"

namespace boneless::eval {

namespace {

Vec3d tri_normal(std::span<const Vec3f> p, const Tri& t) {
  const Vec3d a = p[t[0]].cast<double>(), b = p[t[1]].cast<double>(), c = p[t[2]].cast<double>();
  return (b - a).cross(c - a);
}

}  // namespace

FoldCounter::FoldCounter(std::span<const Vec3f> rest, std::span<const Tri> triangles)
    : tris_(triangles.begin(), triangles.end()), vertex_count_(rest.size()) {
  // Vertex -> triangles on it (compressed rows).
  std::vector<std::uint32_t> vertex_first(rest.size() + 1, 0), on_vertex(3 * tris_.size());
  for (const Tri& t : tris_)
    for (std::uint32_t v : t) ++vertex_first[v + 1];
  for (std::size_t v = 0; v < rest.size(); ++v) vertex_first[v + 1] += vertex_first[v];
  std::vector<std::uint32_t> fill(vertex_first.begin(), vertex_first.end() - 1);
  for (std::uint32_t f = 0; f < tris_.size(); ++f)
    for (std::uint32_t v : tris_[f]) on_vertex[fill[v]++] = f;

  std::vector<Vec3d> n(tris_.size());
  for (std::size_t f = 0; f < tris_.size(); ++f) n[f] = tri_normal(rest, tris_[f]);
  rest_area_.resize(tris_.size());
  for (std::size_t f = 0; f < tris_.size(); ++f) rest_area_[f] = n[f].squaredNorm() > 0.0 ? 1 : 0;
  first_.assign(1, 0);
  std::vector<std::uint32_t> near;
  for (std::uint32_t f = 0; f < tris_.size(); ++f) {
    near.clear();
    if (n[f].squaredNorm() > 0.0)
      for (std::uint32_t v : tris_[f])
        for (std::uint32_t k = vertex_first[v]; k < vertex_first[v + 1]; ++k)
          if (on_vertex[k] != f && n[f].dot(n[on_vertex[k]]) > 0.0) near.push_back(on_vertex[k]);
    std::sort(near.begin(), near.end());
    near.erase(std::unique(near.begin(), near.end()), near.end());
    voters_.insert(voters_.end(), near.begin(), near.end());
    first_.push_back(static_cast<std::uint32_t>(voters_.size()));
  }
}

std::vector<std::uint32_t> FoldCounter::inverted(std::span<const Vec3f> deformed) const {
  BONELESS_ASSERT(deformed.size() == vertex_count_, "deformed mesh must have the rest mesh's vertex count");
  std::vector<Vec3d> n(tris_.size());
  for (std::size_t f = 0; f < tris_.size(); ++f) n[f] = tri_normal(deformed, tris_[f]);
  std::vector<std::uint32_t> out;
  for (std::uint32_t f = 0; f < tris_.size(); ++f) {
    if (!rest_area_[f]) continue;
    if (!(n[f].squaredNorm() > 0.0)) {
      out.push_back(f);
      continue;
    }
    const std::uint32_t voters = first_[f + 1] - first_[f];
    if (voters == 0) continue;
    std::uint32_t against = 0;
    for (std::uint32_t k = first_[f]; k < first_[f + 1]; ++k) against += n[f].dot(n[voters_[k]]) < 0.0 ? 1 : 0;
    if (2 * against > voters) out.push_back(f);
  }
  return out;
}

}  // namespace boneless::eval
