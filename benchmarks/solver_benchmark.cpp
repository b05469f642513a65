// Solver benchmarks: per-frame decode of the generated humanoid walking (40 landmark markers)
// at 10K-200K vertices on 1 and 2 threads, the same with 20 % of the markers invalid, bake time
// at 100K and rig bytes per vertex.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "solver/decoder.h"
#include "solver/rig_file.h"
#include "tests/solver/humanoid_scene.h"

namespace boneless::solver {
namespace {

struct Baked {
  test::HumanoidScene scene;
  std::shared_ptr<const Rig> rig;
};

const Baked& baked(std::size_t vertices) {
  static std::map<std::size_t, std::unique_ptr<Baked>> cache;
  auto& slot = cache[vertices];
  if (!slot) {
    slot = std::make_unique<Baked>();
    slot->scene = test::make_humanoid_scene(vertices);
    BakeOptions o;
    o.threads = 2;
    slot->rig = std::make_shared<const Rig>(bake_rig(slot->scene.mesh, slot->scene.markers, o));
  }
  return *slot;
}

void decode_frames(benchmark::State& state, bool invalid) {
  const Baked& b = baked(std::size_t(state.range(0)));
  DecoderSettings s;
  s.threads = unsigned(state.range(1));
  Decoder dec(b.rig, s);
  // 120 frames of the walk at 60 Hz, precomputed so only the decode is timed.
  std::vector<std::vector<Vec3f>> frames;
  for (int f = 0; f < 120; ++f) frames.push_back(b.scene.targets(f / 60.0));
  std::vector<std::uint8_t> valid(b.rig->marker_count(), 1);
  if (invalid)
    for (std::size_t k = 0; k < valid.size(); k += 5) valid[k] = 0;
  std::size_t f = 0;
  double iters = 0, g_opt = 0, fell = 0, ms_place = 0, ms_coarse = 0, ms_opt = 0, ms_fine = 0;
  for (auto _ : state) {
    const FrameReport& r = dec.decode(frames[f % frames.size()], valid);
    ms_place += r.ms_place;
    ms_coarse += r.ms_coarse;
    ms_opt += r.ms_optimise;
    ms_fine += r.ms_fine;
    iters += r.iterations;
    g_opt += r.energy_opt;
    fell += r.fell_back;
    ++f;
  }
  state.counters["vertices"] = double(b.scene.mesh.vertex_count());
  state.counters["gn_steps"] = benchmark::Counter(iters, benchmark::Counter::kAvgIterations);
  state.counters["G_opt"] = benchmark::Counter(g_opt, benchmark::Counter::kAvgIterations);
  state.counters["fell_back"] = fell;
  state.counters["opt_vertices"] = double(b.rig->hierarchy.opt.size());
  // Per-stage milliseconds from the frame report (place, coarse levels, Gauss-Newton, fine).
  state.counters["ms_place"] = benchmark::Counter(ms_place, benchmark::Counter::kAvgIterations);
  state.counters["ms_coarse"] = benchmark::Counter(ms_coarse, benchmark::Counter::kAvgIterations);
  state.counters["ms_opt"] = benchmark::Counter(ms_opt, benchmark::Counter::kAvgIterations);
  state.counters["ms_fine"] = benchmark::Counter(ms_fine, benchmark::Counter::kAvgIterations);
}

void BM_Decode(benchmark::State& state) { decode_frames(state, false); }
void BM_DecodeInvalid20(benchmark::State& state) { decode_frames(state, true); }

void decode_args(benchmark::internal::Benchmark* b) {
  for (long n : {10000, 50000, 100000, 200000})
    for (long t : {1, 2}) b->Args({n, t});
  b->Unit(benchmark::kMillisecond)->UseRealTime();
}
BENCHMARK(BM_Decode)->Apply(decode_args);
BENCHMARK(BM_DecodeInvalid20)->Apply(decode_args);

void BM_Bake(benchmark::State& state) {
  const test::HumanoidScene scene = test::make_humanoid_scene(std::size_t(state.range(0)));
  BakeOptions o;
  o.threads = unsigned(state.range(1));
  std::size_t bytes = 0;
  for (auto _ : state) {
    const Rig rig = bake_rig(scene.mesh, scene.markers, o);
    state.PauseTiming();
    bytes = serialize_rig(rig).size();
    state.ResumeTiming();
  }
  state.counters["vertices"] = double(scene.mesh.vertex_count());
  state.counters["rig_bytes_per_vertex"] = double(bytes) / double(scene.mesh.vertex_count());
}
BENCHMARK(BM_Bake)->Args({100000, 2})->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

void BM_DecoderLoad(benchmark::State& state) {
  const Baked& b = baked(std::size_t(state.range(0)));
  const std::string bytes = serialize_rig(*b.rig);
  for (auto _ : state) {
    auto rig = std::make_shared<const Rig>(parse_rig(bytes, "bench.rig"));
    Decoder dec(rig);
    benchmark::DoNotOptimize(dec.positions().data());
  }
}
BENCHMARK(BM_DecoderLoad)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace boneless::solver
