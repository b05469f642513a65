// Cross-patch smoothing of the parameterization, dissertation chapter 3.1.2 (figure 3.3): a
// vertex v located on base triangle b is laid out with b and its three neighbours b1, b2, b3
// in a planar equilateral chart E; its neighbours must lie on those four triangles (adjacency
// constraint: every triangle of the mesh stays within one base triangle or two adjacent ones),
// v moves to the mean-value combination of its neighbours (Floater), and the move is undone if
// a triangle would flip or leave the constraint. Repeated until vertices stop moving.
#include "offline/crossparam/smoothing.h"

#include <cmath>

namespace boneless::crossparam {
namespace {

constexpr double kMinArea = 1e-14;

// Edge k of base triangle t that p lies on (exactly one zero weight), or -1.
int edge_of(const BaseLoc& p) {
  int zeros = 0, k = -1;
  for (int i = 0; i < 3; ++i)
    if (p.w[i] == 0.0) {
      ++zeros;
      k = (i + 1) % 3;  // the edge joining the other two corners: corners (i+1, i+2)
    }
  return zeros == 1 ? k : -1;
}

}  // namespace

SmoothingStats smooth_on_base(const RefinableMesh& mesh, const BaseMesh& base, const std::vector<Chart>& charts,
                              const MeanValueWeights& weights, const std::vector<std::uint8_t>& fixed,
                              std::vector<BaseLoc>& loc, const SmoothingOptions& options) {
  SmoothingStats stats;
  const std::size_t n = mesh.vertex_count();
  std::vector<unsigned> mask;
  std::vector<Vec2d> pos;
  for (int sweep = 0; sweep < options.max_sweeps; ++sweep) {
    ++stats.sweeps;
    double largest = 0;
    for (std::uint32_t v = 0; v < n; ++v) {
      if (fixed[v]) continue;
      const std::uint32_t begin = weights.offset[v], end = weights.offset[v + 1];
      const std::size_t m = end - begin;
      std::uint32_t centers[2] = {loc[v].tri, kInvalidIndex};
      if (const int k = edge_of(loc[v]); k >= 0) centers[1] = base.neighbor[loc[v].tri][k];
      for (std::uint32_t c : centers) {
        if (c == kInvalidIndex) continue;
        const Chart& chart = charts[c];
        if (!(chart.regions_of(loc[v]) & 1u)) continue;
        mask.resize(m);
        pos.resize(m);
        bool ok = true;
        Vec2d target = Vec2d::Zero();
        for (std::size_t k = 0; k < m && ok; ++k) {
          const BaseLoc& u = loc[weights.ring[begin + k]];
          mask[k] = chart.regions_of(u);
          if (mask[k] & 1u) {
            pos[k] = chart.position(u, 0);
          } else if (mask[k] == 2u || mask[k] == 4u || mask[k] == 8u) {
            pos[k] = chart.position(u, mask[k] == 2u ? 1 : mask[k] == 4u ? 2 : 3);
          } else {
            ok = false;  // outside the chart, or ambiguous (a valence-3 base vertex)
          }
          target += weights.weight[begin + k] * pos[k];
        }
        if (!ok) {
          ++stats.rejected_adjacency;
          continue;
        }
        const Vec2d old = chart.position(loc[v], 0);
        if ((target - old).norm() < 1e-12) break;
        const auto moved = chart.locate(target);
        if (!moved) {
          ++stats.rejected_adjacency;
          break;
        }
        const unsigned mv = chart.regions_of(*moved);
        bool legal = true, flip = false;
        for (std::size_t k = 0; k < m; ++k) {
          const std::size_t k1 = (k + 1) % m;
          if (!masks_share_pair(mv, mask[k], mask[k1])) legal = false;
          if (signed_area(target, pos[k], pos[k1]) <= kMinArea) flip = true;
        }
        if (!legal) {
          ++stats.rejected_adjacency;
        } else if (flip) {
          ++stats.rejected_flip;
        } else {
          if (moved->tri != loc[v].tri && !(chart.regions_of(loc[v]) & mv & ~0u)) ++stats.migrations;
          largest = std::max(largest, (target - old).norm());
          loc[v] = *moved;
          ++stats.moves;
        }
        break;
      }
    }
    if (largest < options.stop_movement) break;
  }
  return stats;
}

}  // namespace boneless::crossparam
