// Core costs: halfedge construction per million faces, thread-pool dispatch overhead at the
// small grain sizes the solver uses (one hierarchy level of a few hundred vertices), welding.
#include <benchmark/benchmark.h>

#include <atomic>
#include <cmath>

#include "core/halfedge.h"
#include "core/mesh.h"
#include "assets/shapes.h"
#include "core/thread_pool.h"

namespace {

using namespace boneless;

// Halfedge build on an icosphere of 4^s * 20 faces. Reports faces per second (the inverse
// of seconds per face); BENCHMARKS.md converts to ms per million faces.
void BM_HalfedgeBuild(benchmark::State& state) {
  Mesh m = make_icosphere(int(state.range(0)));
  for (auto _ : state) {
    HalfedgeMesh he(m.vertex_count(), m.triangles);
    benchmark::DoNotOptimize(he.report().edges);
  }
  state.counters["faces"] = double(m.triangle_count());
  state.SetItemsProcessed(state.iterations() * int64_t(m.triangle_count()));
}
BENCHMARK(BM_HalfedgeBuild)->Arg(5)->Arg(7)->Unit(benchmark::kMillisecond);

void BM_Weld(benchmark::State& state) {
  Mesh m = make_icosphere(int(state.range(0)));
  // Split every triangle's corners apart, as a non-indexed glTF does.
  Mesh split;
  for (const Tri& t : m.triangles) {
    std::uint32_t base = std::uint32_t(split.positions.size());
    for (std::uint32_t v : t) split.positions.push_back(m.positions[v]);
    split.triangles.push_back({base, base + 1, base + 2});
  }
  for (auto _ : state) {
    WeldedMesh w = weld(split);
    benchmark::DoNotOptimize(w.positions.data());
  }
  state.SetItemsProcessed(state.iterations() * int64_t(split.vertex_count()));
}
BENCHMARK(BM_Weld)->Arg(6)->Unit(benchmark::kMillisecond);

// One parallel_for over n items of trivial work: the time is the dispatch overhead.
void BM_ParallelForDispatch(benchmark::State& state) {
  const unsigned threads = unsigned(state.range(0));
  const std::size_t n = std::size_t(state.range(1));
  const std::size_t grain = std::size_t(state.range(2));
  ThreadPool pool(threads);
  std::vector<float> data(n, 1.0f);
  for (auto _ : state) {
    pool.parallel_for(n, grain, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) data[i] = data[i] * 0.5f + 1.0f;
    });
    benchmark::ClobberMemory();
  }
  state.SetLabel(std::to_string(threads) + " threads, n=" + std::to_string(n) + ", grain=" + std::to_string(grain));
}
BENCHMARK(BM_ParallelForDispatch)
    ->Args({1, 256, 64})
    ->Args({2, 256, 64})
    ->Args({2, 512, 128})
    ->Args({2, 4096, 256})
    ->Unit(benchmark::kMicrosecond);

// The same work done serially and split over the pool: the ratio is the real speedup for a
// level of realistic per-vertex cost (about 100 ns per vertex, like an encoding decode).
void BM_ParallelForLevel(benchmark::State& state) {
  const unsigned threads = unsigned(state.range(0));
  const std::size_t n = std::size_t(state.range(1));
  ThreadPool pool(threads);
  std::vector<double> data(n, 1.0);
  for (auto _ : state) {
    pool.parallel_for(n, 64, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) {
        double x = data[i];
        for (int k = 0; k < 40; ++k) x = std::sqrt(x * x + 1.0) * 0.999;
        data[i] = x;
      }
    });
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ParallelForLevel)->Args({1, 500})->Args({2, 500})->Args({1, 5000})->Args({2, 5000})->Unit(benchmark::kMicrosecond);

}  // namespace
