// Viterbi decoding (dissertation chapter 8, 8.1.2, citing [63]) over a trellis whose columns are
// the candidate states of each observation: delta_t(b) = e_t(b) + max_a (delta_{t-1}(a) + T_t(a, b)),
// with back-pointers, and the best final state traced back.
#include "offline/contours/viterbi.h"

#include <limits>

#include "core/error.h"

namespace boneless::contours {

ViterbiResult viterbi(std::span<const std::vector<double>> emission,
                      const std::function<double(std::size_t t, std::uint32_t a, std::uint32_t b)>& transition) {
  ViterbiResult result;
  const std::size_t n = emission.size();
  if (n == 0) return result;
  constexpr double kNegInf = -std::numeric_limits<double>::infinity();
  std::vector<std::vector<std::uint32_t>> back(n);
  std::vector<double> delta(emission[0].begin(), emission[0].end()), next;
  BONELESS_ASSERT(!delta.empty(), "every observation needs a candidate");
  for (std::size_t t = 1; t < n; ++t) {
    const std::size_t m = emission[t].size();
    BONELESS_ASSERT(m > 0, "every observation needs a candidate");
    next.assign(m, kNegInf);
    back[t].assign(m, 0);
    for (std::uint32_t b = 0; b < m; ++b) {
      double best = kNegInf;
      std::uint32_t arg = 0;
      for (std::uint32_t a = 0; a < delta.size(); ++a) {
        if (delta[a] == kNegInf) continue;
        const double v = delta[a] + transition(t, a, b);
        if (v > best) {
          best = v;
          arg = a;
        }
      }
      next[b] = best == kNegInf ? kNegInf : best + emission[t][b];
      back[t][b] = arg;
    }
    delta.swap(next);
  }
  std::uint32_t last = 0;
  double best = kNegInf;
  for (std::uint32_t b = 0; b < delta.size(); ++b)
    if (delta[b] > best) {
      best = delta[b];
      last = b;
    }
  result.log_probability = best;
  result.path.assign(n, 0);
  result.path[n - 1] = last;
  for (std::size_t t = n - 1; t > 0; --t) result.path[t - 1] = back[t][result.path[t]];
  return result;
}

}  // namespace boneless::contours
