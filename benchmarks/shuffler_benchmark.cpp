// Time of the chapter-7 segmentation (boneless segment) at 100K triangles on 2 threads: the
// procedural humanoid, and a PSB human subdivided to 127K triangles when the data is staged.
// CGAL's SDF segmentation on the same sizes is timed by the shuffler_psb harness.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "assets/shapes.h"
#include "core/thread_pool.h"
#include "meshio/mesh_io.h"
#include "offline/shuffler/segment.h"

namespace {

using namespace boneless;

void run(benchmark::State& state, const Mesh& m) {
  ThreadPool pool(2);
  shuffler::SegmentOptions opt;
  opt.pool = &pool;
  std::size_t parts = 0;
  for (auto _ : state) {
    auto s = shuffler::segment(m.positions, m.triangles, opt);
    parts = s.part_count;
    benchmark::DoNotOptimize(s.labels.data());
  }
  state.counters["triangles"] = static_cast<double>(m.triangles.size());
  state.counters["parts"] = static_cast<double>(parts);
}

void BM_SegmentHumanoid100K(benchmark::State& state) {
  static const Mesh m = make_humanoid(50000);
  run(state, m);
}
BENCHMARK(BM_SegmentHumanoid100K)->Unit(benchmark::kSecond)->Iterations(3)->UseRealTime();

void BM_SegmentPsb17Subdivided(benchmark::State& state) {
  const auto path = std::filesystem::path(BONELESS_DEFAULT_DATA_DIR) / "seg/psb/off/17.off";
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("PSB data not staged");
    return;
  }
  static const Mesh m = subdivide_midpoint(read_mesh(path));
  run(state, m);
}
BENCHMARK(BM_SegmentPsb17Subdivided)->Unit(benchmark::kSecond)->Iterations(3)->UseRealTime();

}  // namespace
