// Edge-split refinement of a closed triangle mesh (chapter 3.1.1, Steiner vertices; also the
// edge splits of the compatible remeshing in 3.1.3).
#include "offline/crossparam/refinable_mesh.h"

#include <algorithm>

#include "core/error.h"

namespace boneless::crossparam {

RefinableMesh::RefinableMesh(std::span<const Vec3f> positions, std::span<const Tri> triangles)
    : tris_(triangles.begin(), triangles.end()), input_vertices_(positions.size()) {
  positions_.reserve(positions.size());
  for (const Vec3f& p : positions) positions_.push_back(p.cast<double>());
  const std::size_t nh = 3 * tris_.size();
  opp_.assign(nh, kInvalidIndex);
  out_.assign(positions.size(), kInvalidIndex);
  input_face_.resize(tris_.size());
  for (std::uint32_t f = 0; f < tris_.size(); ++f) input_face_[f] = f;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keys(nh);
  for (std::uint32_t h = 0; h < nh; ++h) {
    const std::uint64_t a = from(h), b = to(h);
    keys[h] = {std::min(a, b) << 32 | std::max(a, b), h};
    out_[a] = h;
  }
  std::sort(keys.begin(), keys.end());
  for (std::size_t i = 0; i + 1 < keys.size(); i += 2) {
    BONELESS_ASSERT(keys[i].first == keys[i + 1].first, "RefinableMesh needs a closed manifold mesh");
    link(keys[i].second, keys[i + 1].second);
  }
}

void RefinableMesh::one_ring(std::uint32_t v, std::vector<std::uint32_t>& ring) const {
  ring.clear();
  const std::uint32_t h0 = out_[v];
  std::uint32_t h = h0;
  do {
    ring.push_back(to(h));
    h = rotate_ccw(h);
  } while (h != h0 && ring.size() < 100000);
}

std::uint32_t RefinableMesh::find_halfedge(std::uint32_t a, std::uint32_t b) const {
  const std::uint32_t h0 = out_[a];
  std::uint32_t h = h0;
  do {
    if (to(h) == b) return h;
    h = rotate_ccw(h);
  } while (h != h0);
  return kInvalidIndex;
}

std::uint32_t RefinableMesh::split_edge(std::uint32_t h) {
  const std::uint32_t g = opp_[h];
  const std::uint32_t f = h / 3, f2 = g / 3;
  const std::uint32_t a = from(h), b = to(h), c = to(next(h)), d = to(next(g));
  const std::uint32_t o_bc = opp_[next(h)], o_ca = opp_[prev(h)];
  const std::uint32_t o_ad = opp_[next(g)], o_db = opp_[prev(g)];
  const std::uint32_t m = static_cast<std::uint32_t>(positions_.size());
  positions_.push_back(0.5 * (positions_[a] + positions_[b]));
  const std::uint32_t f3 = static_cast<std::uint32_t>(tris_.size()), f4 = f3 + 1;
  tris_[f] = {a, m, c};
  tris_[f2] = {b, m, d};
  tris_.push_back({m, b, c});
  tris_.push_back({m, a, d});
  input_face_.push_back(input_face_[f]);
  input_face_.push_back(input_face_[f2]);
  opp_.resize(3 * tris_.size(), kInvalidIndex);
  link(3 * f + 2, o_ca);
  link(3 * f3 + 1, o_bc);
  link(3 * f3 + 2, 3 * f + 1);
  link(3 * f2 + 0, 3 * f3 + 0);
  link(3 * f2 + 2, o_db);
  link(3 * f4 + 0, 3 * f + 0);
  link(3 * f4 + 1, o_ad);
  link(3 * f4 + 2, 3 * f2 + 1);
  out_.push_back(3 * f + 1);
  out_[a] = 3 * f + 0;
  out_[b] = 3 * f3 + 1;
  out_[c] = 3 * f + 2;
  out_[d] = 3 * f2 + 2;
  return m;
}

}  // namespace boneless::crossparam
