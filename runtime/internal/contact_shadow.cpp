// Contact shadow occlusion grid (see contact_shadow.h).
#include "runtime/internal/contact_shadow.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace boneless::runtime {

ShadowGrid compute_shadow_grid(std::span<const Vec3f> positions, float ground_y, float falloff) {
  ShadowGrid g;
  if (positions.empty() || !(falloff > 0.0f)) return g;
  const std::size_t stride = std::max<std::size_t>(1, positions.size() / 65536);
  float min_x = std::numeric_limits<float>::infinity(), max_x = -min_x, min_z = min_x, max_z = -min_x;
  for (std::size_t i = 0; i < positions.size(); i += stride) {
    min_x = std::min(min_x, positions[i].x()), max_x = std::max(max_x, positions[i].x());
    min_z = std::min(min_z, positions[i].z()), max_z = std::max(max_z, positions[i].z());
  }
  const float margin = 2.5f * falloff;
  const float side = std::max(max_x - min_x, max_z - min_z) + 2.0f * margin;
  g.cell = std::max(side / kShadowGrid, 1e-6f);
  g.origin_x = 0.5f * (min_x + max_x) - 0.5f * kShadowGrid * g.cell;
  g.origin_z = 0.5f * (min_z + max_z) - 0.5f * kShadowGrid * g.cell;

  std::array<float, kShadowGrid * kShadowGrid> height;
  height.fill(std::numeric_limits<float>::infinity());
  for (std::size_t i = 0; i < positions.size(); i += stride) {
    const Vec3f& p = positions[i];
    const int cx = std::clamp(static_cast<int>((p.x() - g.origin_x) / g.cell), 0, kShadowGrid - 1);
    const int cz = std::clamp(static_cast<int>((p.z() - g.origin_z) / g.cell), 0, kShadowGrid - 1);
    float& h = height[cz * kShadowGrid + cx];
    h = std::min(h, std::max(p.y() - ground_y, 0.0f));
  }
  std::array<float, kShadowGrid * kShadowGrid> occ, tmp;
  for (int i = 0; i < kShadowGrid * kShadowGrid; ++i)
    occ[i] = std::isinf(height[i]) ? 0.0f : std::exp(-height[i] / falloff);
  const float w[7] = {0.0366f, 0.1113f, 0.2168f, 0.2707f, 0.2168f, 0.1113f, 0.0366f};  // Gaussian, sigma 1.5 cells
  for (int z = 0; z < kShadowGrid; ++z)
    for (int x = 0; x < kShadowGrid; ++x) {
      float s = 0;
      for (int k = -3; k <= 3; ++k) {
        const int xx = x + k;
        if (xx >= 0 && xx < kShadowGrid) s += w[k + 3] * occ[z * kShadowGrid + xx];
      }
      tmp[z * kShadowGrid + x] = s;
    }
  for (int z = 0; z < kShadowGrid; ++z)
    for (int x = 0; x < kShadowGrid; ++x) {
      float s = 0;
      for (int k = -3; k <= 3; ++k) {
        const int zz = z + k;
        if (zz >= 0 && zz < kShadowGrid) s += w[k + 3] * tmp[zz * kShadowGrid + x];
      }
      g.occlusion[z * kShadowGrid + x] = s;
    }
  return g;
}

}  // namespace boneless::runtime
