// Solver benchmarks: per-frame decode of the generated humanoid walking (40 landmark markers)
// at 10K-200K vertices on 1 and 2 threads, the same with 20 % of the markers invalid, decode of
// subdivided real meshes from ../shared/data (40 farthest-point markers, a twisting animation),
// bake time at 100K and rig bytes per vertex.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include <Eigen/Geometry>
#include <filesystem>

#include "meshio/mesh_io.h"
#include "assets/shapes.h"
#include "solver/decoder.h"
#include "solver/rig_file.h"
#include "tests/solver/humanoid_scene.h"
#include "tests/solver/solver_test_util.h"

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

// Real meshes, midpoint-subdivided to reach the size classes: camel (9,770 V), camel once
// (39,074 V), armadillo once (104,002 V), camel twice (156,290 V).
struct RealCase {
  const char* file;
  int subdivisions;
};
constexpr RealCase kRealCases[] = {{"meshes/cgal/camel.off", 0},
                                   {"meshes/cgal/camel.off", 1},
                                   {"meshes/cgal/armadillo.off", 1},
                                   {"meshes/cgal/camel.off", 2}};

struct BakedReal {
  Mesh mesh;
  std::shared_ptr<const Rig> rig;
  Vec3d center, axis;
  double half_length = 1.0;
};

std::string data_dir() {
  const char* env = std::getenv("BONELESS_DATA");
  return env ? env : BONELESS_DEFAULT_DATA_DIR;
}

const BakedReal* baked_real(std::size_t index) {
  static std::map<std::size_t, std::unique_ptr<BakedReal>> cache;
  auto& slot = cache[index];
  if (!slot) {
    const std::string path = data_dir() + "/" + kRealCases[index].file;
    if (!std::filesystem::exists(path)) return nullptr;
    slot = std::make_unique<BakedReal>();
    slot->mesh = read_mesh(path);
    for (int s = 0; s < kRealCases[index].subdivisions; ++s) slot->mesh = subdivide_midpoint(slot->mesh);
    BakeOptions o;
    o.threads = 2;
    slot->rig = std::make_shared<const Rig>(
        bake_rig(slot->mesh, test::bindings(test::farthest_points(slot->mesh, 40)), o, path));
    const BoundingBox box = bounding_box(slot->mesh.positions);
    const Vec3d ext = (box.max - box.min).cast<double>();
    int a = 0;
    for (int i = 1; i < 3; ++i)
      if (ext[i] > ext[a]) a = i;
    slot->center = 0.5 * (box.max + box.min).cast<double>();
    slot->axis = Vec3d::Unit(a);
    slot->half_length = 0.5 * ext[a];
  }
  return slot.get();
}

// Marker targets at time t: a twist about the mesh's longest axis, up to +-40 degrees at its ends,
// swinging at 1 Hz, plus a small bend; smooth, so every frame is a plausible large edit.
std::vector<Vec3f> twist_targets(const BakedReal& b, double t) {
  std::vector<Vec3f> out;
  const double amp = 0.7 * std::sin(2.0 * 3.14159265358979 * t);
  for (std::uint32_t v : b.rig->marker_vertices()) {
    const Vec3d p = b.mesh.positions[v].cast<double>() - b.center;
    const double s = p.dot(b.axis) / b.half_length;  // -1 .. 1 along the axis
    const Eigen::AngleAxisd twist(amp * s, b.axis);
    const Vec3d bent = twist * p + 0.1 * amp * b.half_length * s * s * b.axis.unitOrthogonal();
    out.push_back((bent + b.center).cast<float>());
  }
  return out;
}

void BM_DecodeReal(benchmark::State& state) {
  const BakedReal* b = baked_real(std::size_t(state.range(0)));
  if (!b) {
    state.SkipWithError("../shared/data not found (set BONELESS_DATA)");
    return;
  }
  DecoderSettings s;
  s.threads = unsigned(state.range(1));
  Decoder dec(b->rig, s);
  std::vector<std::vector<Vec3f>> frames;
  for (int f = 0; f < 60; ++f) frames.push_back(twist_targets(*b, f / 60.0));
  std::size_t f = 0;
  double fell = 0, g_opt = 0;
  for (auto _ : state) {
    const FrameReport& r = dec.decode(frames[f++ % frames.size()]);
    fell += r.fell_back;
    g_opt += r.energy_opt;
  }
  state.counters["vertices"] = double(b->mesh.vertex_count());
  state.counters["fell_back"] = fell;
  state.counters["G_opt"] = benchmark::Counter(g_opt, benchmark::Counter::kAvgIterations);
  state.SetLabel(std::string(kRealCases[state.range(0)].file) + " x" + std::to_string(kRealCases[state.range(0)].subdivisions));
}
BENCHMARK(BM_DecodeReal)
    ->ArgsProduct({{0, 1, 2, 3}, {1, 2}})
    ->ArgNames({"mesh", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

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
