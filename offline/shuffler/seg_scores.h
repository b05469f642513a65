// Scores of the Princeton Segmentation Benchmark (Chen, Golovinskiy, Funkhouser 2009) for
// comparing a segmentation with a human one. Lower is better for both.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/types.h"

namespace boneless::shuffler {

// Rand Index error, 1 - RI: the fraction of face pairs on which the two labellings disagree
// (same segment in one, different in the other), over all N(N-1)/2 pairs, by face count as in
// the paper. 0 for identical labellings up to renaming. Both spans must have the same length.
double rand_index_error(std::span<const std::uint32_t> a, std::span<const std::uint32_t> b);

// Cut discrepancy: the mean geodesic distance (along mesh edges) from the cuts of `a` to the
// nearest cut of `b`, plus the same from b to a, divided by the mesh's average radius (mean
// distance of the surface from its area centroid). Cut = an edge between faces of different
// labels; its distance is the mean of its two ends, weighted by its length. 0 when both have
// no cut; NaN when exactly one has none (the score is undefined then).
double cut_discrepancy(std::span<const Vec3f> positions, std::span<const Tri> triangles,
                       std::span<const std::uint32_t> a, std::span<const std::uint32_t> b);

// Both scores of one candidate against several references (the human segmentations of a mesh),
// averaged as the benchmark averages them; cut discrepancies that are NaN are left out of their
// mean (cut_pairs says how many counted).
struct SegScores {
  double rand_index_error = 0;
  double cut_discrepancy = 0;
  std::size_t references = 0, cut_pairs = 0;
};
SegScores score_against(std::span<const Vec3f> positions, std::span<const Tri> triangles,
                        std::span<const std::uint32_t> candidate,
                        const std::vector<std::vector<std::uint32_t>>& references);

}  // namespace boneless::shuffler
