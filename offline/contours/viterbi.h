// The Viterbi algorithm on a sparse trellis (dissertation chapter 8, 8.1.2: "The HMM problem is
// solved using the well-known Viterbi algorithm"): the most likely left-to-right path of hidden
// states through a sequence of observations, each observation with its own candidate states.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace boneless::contours {

struct ViterbiResult {
  std::vector<std::uint32_t> path;  // per observation, the index of the chosen candidate
  double log_probability = 0.0;     // of the path: sum of its emission and transition logs
};

// emission[t][c]: log P(observation t | candidate c of observation t). transition(t, a, b):
// log P(candidate b at t | candidate a at t - 1), called for t >= 1. Log values may be -infinity
// (impossible); every observation needs at least one candidate (BONELESS_ASSERT). Ties go to the
// lowest candidate index, so the result is deterministic. When every path is impossible the
// result's log_probability is -infinity and the path is still a valid index sequence.
// Cost: sum_t |candidates(t - 1)| * |candidates(t)| transition calls.
ViterbiResult viterbi(std::span<const std::vector<double>> emission,
                      const std::function<double(std::size_t t, std::uint32_t a, std::uint32_t b)>& transition);

}  // namespace boneless::contours
