// Floater's mean-value weights of every vertex with respect to its one-ring (3D angles), the
// weights of both the patch parameterization and the smoothing (chapter 3.1.2).
#pragma once

#include <cstdint>
#include <vector>

#include "offline/crossparam/refinable_mesh.h"

namespace boneless::crossparam {

// Compressed rows: vertex v's neighbours are ring[offset[v] .. offset[v+1]) in counter-clockwise
// order, weight[k] the mean-value weight of ring[k] (positive, normalised to sum 1 per vertex).
struct MeanValueWeights {
  std::vector<std::uint32_t> offset, ring;
  std::vector<double> weight;
};

// w_j = (tan(a_{j-1}/2) + tan(a_j/2)) / |v_j - v| with a_j the angle at v between v_j and
// v_{j+1}; a zero-length edge or degenerate angle falls back to a uniform weight.
MeanValueWeights mean_value_weights(const RefinableMesh& mesh);

}  // namespace boneless::crossparam
