#include "core/thread_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <numeric>
#include <stdexcept>

namespace boneless {
namespace {

TEST(ThreadPool, CoversEveryIndexExactlyOnce) {
  for (unsigned threads : {1u, 2u, 4u}) {
    ThreadPool pool(threads);
    EXPECT_EQ(pool.thread_count(), threads);
    for (std::size_t n : {0u, 1u, 7u, 100u, 10007u}) {
      for (std::size_t grain : {0u, 1u, 3u, 64u}) {
        std::vector<std::atomic<int>> hits(n);
        pool.parallel_for(n, grain, [&](std::size_t b, std::size_t e) {
          ASSERT_LE(b, e);
          if (grain) {
            ASSERT_LE(e - b, grain);
          }
          for (std::size_t i = b; i < e; ++i) hits[i].fetch_add(1);
        });
        for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(hits[i].load(), 1) << "n=" << n << " i=" << i;
      }
    }
  }
}

TEST(ThreadPool, AffineCoversEveryIndexOnceAndMixesWithParallelFor) {
  for (unsigned threads : {1u, 2u, 4u}) {
    ThreadPool pool(threads);
    for (std::size_t n : {0u, 1u, 5u, 8u, 9u, 1000u, 10007u}) {
      std::vector<std::atomic<int>> hits(n);
      pool.parallel_for_affine(n, [&](std::size_t b, std::size_t e) {
        ASSERT_LE(b, e);
        ASSERT_LE(e, n);
        for (std::size_t i = b; i < e; ++i) hits[i].fetch_add(1);
      });
      for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(hits[i].load(), 1) << "threads=" << threads << " n=" << n << " i=" << i;
      // The other kind of dispatch right after works too (workers switch modes).
      std::atomic<std::size_t> sum{0};
      pool.parallel_for(n, 3, [&](std::size_t b, std::size_t e) { sum += e - b; });
      EXPECT_EQ(sum.load(), n);
    }
  }
}

TEST(ThreadPool, AffineRethrowsAndStaysUsable) {
  ThreadPool pool(2);
  EXPECT_THROW(pool.parallel_for_affine(1000, [](std::size_t b, std::size_t) {
    if (b == 0) throw std::runtime_error("stripe failed");
  }),
               std::runtime_error);
  std::atomic<std::size_t> sum{0};
  pool.parallel_for_affine(1000, [&](std::size_t b, std::size_t e) { sum += e - b; });
  EXPECT_EQ(sum.load(), 1000u);
}

TEST(ThreadPool, ManyBackToBackDispatches) {
  ThreadPool pool(2);
  std::vector<double> data(500, 1.0);
  for (int round = 0; round < 2000; ++round)
    pool.parallel_for(data.size(), 50, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) data[i] += 1.0;
    });
  for (double d : data) EXPECT_EQ(d, 2001.0);
}

TEST(ThreadPool, RethrowsTheFirstException) {
  ThreadPool pool(2);
  EXPECT_THROW(pool.parallel_for(1000, 10,
                                 [](std::size_t b, std::size_t) {
                                   if (b == 500) throw std::runtime_error("boom");
                                 }),
               std::runtime_error);
  // The pool still works afterwards.
  std::atomic<int> count{0};
  pool.parallel_for(100, 1, [&](std::size_t b, std::size_t e) { count += int(e - b); });
  EXPECT_EQ(count.load(), 100);
}

TEST(ThreadPool, NestedCallRunsInline) {
  ThreadPool pool(2);
  std::atomic<int> count{0};
  pool.parallel_for(8, 1, [&](std::size_t, std::size_t) {
    pool.parallel_for(10, 2, [&](std::size_t b, std::size_t e) { count += int(e - b); });
  });
  EXPECT_EQ(count.load(), 80);
}

}  // namespace
}  // namespace boneless
