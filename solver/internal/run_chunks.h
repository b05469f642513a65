// The optimisation level's parallel loop, shared by Gauss-Newton and ARAP.
#pragma once

#include <algorithm>
#include <cstddef>
#include <functional>

#include "core/thread_pool.h"

namespace boneless::solver {

// Small chunks: the optimisation level has a few thousand vertices, and two threads need several
// chunks each to balance.
inline constexpr std::size_t kChunk = 256;

// Runs fn(begin, end) over [0, n) in chunks of kChunk, on the pool when there is one and more than
// one chunk. Affine: the same chunks go to the same thread at every call, so the per-vertex arrays
// the iterations write stay in one core's cache.
inline void run_chunks(ThreadPool* pool, std::size_t n, const std::function<void(std::size_t, std::size_t)>& fn) {
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  auto body = [&](std::size_t b, std::size_t e) {
    for (std::size_t c = b; c < e; ++c) fn(c * kChunk, std::min(n, (c + 1) * kChunk));
  };
  if (pool && chunks > 1)
    pool->parallel_for_affine(chunks, body);
  else
    body(0, chunks);
}

}  // namespace boneless::solver
