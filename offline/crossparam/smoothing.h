// Smoothing of a mesh's map onto the base domain across patch boundaries (chapter 3.1.2,
// figure 3.3): vertices migrate between patches, boundaries straighten, and a move that would
// flip a triangle is undone.
#pragma once

#include <vector>

#include "offline/crossparam/base_domain.h"
#include "offline/crossparam/mean_value.h"

namespace boneless::crossparam {

struct SmoothingOptions {
  int max_sweeps = 60;          // Gauss-Seidel sweeps over all vertices
  double stop_movement = 1e-5;  // stop when no vertex moved farther (base-triangle edge = 1)
};

struct SmoothingStats {
  int sweeps = 0;
  std::size_t moves = 0;            // accepted moves, all sweeps together
  std::size_t rejected_flip = 0;    // moves undone because a triangle would flip
  std::size_t rejected_adjacency = 0;  // moves refused by the adjacency constraint
  std::size_t migrations = 0;       // accepted moves into another base triangle
};

// Moves every non-feature vertex to the mean-value average of its neighbours, laid out in the
// equilateral chart of its base triangle and the three neighbours. `fixed[v]` != 0 keeps v
// (features). `loc` must be a valid map (no flipped triangle, every triangle inside one base
// triangle or two adjacent ones); it stays one.
SmoothingStats smooth_on_base(const RefinableMesh& mesh, const BaseMesh& base, const std::vector<Chart>& charts,
                              const MeanValueWeights& weights, const std::vector<std::uint8_t>& fixed,
                              std::vector<BaseLoc>& loc, const SmoothingOptions& options);

// The region pair test shared by smoothing and the maps: true when some chart region pair
// {centre, neighbour j} meets each of the three region masks.
inline bool masks_share_pair(unsigned a, unsigned b, unsigned c) {
  if (a & b & c & 1u) return true;
  for (int j = 0; j < 3; ++j) {
    const unsigned r = 1u | (2u << j);
    if ((a & r) && (b & r) && (c & r)) {
      // All three must fit one pair; a vertex only in the centre fits every pair.
      return true;
    }
  }
  return false;
}

}  // namespace boneless::crossparam
