// Midpoint subdivision of a skinned glTF character (eval/skinned_subdivision.h). Test and
// benchmark material, not a chapter's method: the dissertation's chapter 6 evaluates on captured
// characters of 10K-100K vertices; this makes one of that size from a small skinned file.
#include "eval/skinned_subdivision.h"

#include <algorithm>
#include <unordered_map>
#include <utility>

namespace boneless::eval {

GltfAsset subdivide_skinned(const GltfAsset& asset) {
  const Mesh& in = asset.mesh;
  if (in.triangles.empty()) return asset;
  GltfAsset out = asset;
  Mesh& m = out.mesh;
  m.triangles.clear();
  m.face_labels.clear();
  const bool skinned = !asset.joints.empty() && asset.joints.size() == in.vertex_count() &&
                       asset.weights.size() == in.vertex_count();
  const bool normals = in.normals.size() == in.vertex_count(), uvs = in.uvs.size() == in.vertex_count();
  const bool sources = asset.vertex_source.size() == in.vertex_count();
  std::unordered_map<std::uint64_t, std::uint32_t> mid;
  mid.reserve(3 * in.triangles.size() / 2 + 3);
  auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
    const std::uint64_t key = std::uint64_t(std::min(a, b)) << 32 | std::max(a, b);
    auto [it, inserted] = mid.try_emplace(key, static_cast<std::uint32_t>(m.positions.size()));
    if (!inserted) return it->second;
    m.positions.push_back(0.5f * (in.positions[a] + in.positions[b]));
    if (normals) {
      Vec3f n = in.normals[a] + in.normals[b];
      const float len = n.norm();
      m.normals.push_back(len > 0 ? Vec3f(n / len) : in.normals[a]);
    }
    if (uvs) m.uvs.push_back(0.5f * (in.uvs[a] + in.uvs[b]));
    if (sources) out.vertex_source.push_back(asset.vertex_source[a]);
    if (skinned) {
      std::vector<std::pair<std::uint16_t, float>> w;  // joint, mean weight
      float sum = 0;
      for (std::uint32_t end : {a, b})
        for (int k = 0; k < 4; ++k) {
          const float wk = 0.5f * asset.weights[end][std::size_t(k)];
          if (wk == 0) continue;
          sum += wk;
          const std::uint16_t j = asset.joints[end][std::size_t(k)];
          auto found = std::find_if(w.begin(), w.end(), [&](const auto& e) { return e.first == j; });
          if (found == w.end()) w.push_back({j, wk}); else found->second += wk;
        }
      std::stable_sort(w.begin(), w.end(), [](const auto& x, const auto& y) { return x.second > y.second; });
      if (w.size() > 4) w.resize(4);
      float kept = 0;
      for (const auto& e : w) kept += e.second;
      std::array<std::uint16_t, 4> joints{};
      std::array<float, 4> weights{};
      for (std::size_t k = 0; k < w.size(); ++k) {
        joints[k] = w[k].first;
        weights[k] = kept > 0 ? w[k].second * (sum / kept) : 0.0f;
      }
      out.joints.push_back(joints);
      out.weights.push_back(weights);
    }
    return it->second;
  };
  const bool labels = in.face_labels.size() == in.triangles.size();
  m.triangles.reserve(in.triangles.size() * 4);
  for (std::size_t f = 0; f < in.triangles.size(); ++f) {
    const Tri& t = in.triangles[f];
    const std::uint32_t ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
    m.triangles.push_back({t[0], ab, ca});
    m.triangles.push_back({t[1], bc, ab});
    m.triangles.push_back({t[2], ca, bc});
    m.triangles.push_back({ab, bc, ca});
    if (labels) m.face_labels.insert(m.face_labels.end(), 4, in.face_labels[f]);
  }
  return out;
}

GltfAsset subdivide_skinned_to(const GltfAsset& asset, std::size_t min_vertices, int* times) {
  GltfAsset a = asset;
  int n = 0;
  while (a.mesh.vertex_count() < min_vertices && !a.mesh.triangles.empty()) {
    a = subdivide_skinned(a);
    ++n;
  }
  if (times) *times = n;
  return a;
}

}  // namespace boneless::eval
