// mocap_io throughput: C3D and BVH whole-file reads (frames/s, bytes/s), per-frame streaming
// cost (sequential and random seeks), BVH forward kinematics, retargeting, and the peak RSS
// growth while streaming a long generated clip (should stay ~0: frames are read on demand).
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>

#include "mocap_io/bvh_kinematics.h"
#include "mocap_io/bvh_reader.h"
#include "mocap_io/bvh_stream.h"
#include "mocap_io/c3d_reader.h"
#include "mocap_io/c3d_stream.h"
#include "mocap_io/c3d_writer.h"
#include "mocap_io/retarget.h"

namespace {

using namespace boneless;
using namespace boneless::mocap;

std::filesystem::path data(const std::string& rel) {
  const char* env = std::getenv("BONELESS_DATA");
  return std::filesystem::path(env && *env ? env : BONELESS_DEFAULT_DATA_DIR) / rel;
}

// Resident set size now (kB), from /proc/self/statm.
long rss_kb() {
  std::ifstream f("/proc/self/statm");
  long pages = 0, resident = 0;
  f >> pages >> resident;
  return resident * (::sysconf(_SC_PAGESIZE) / 1024);
}

std::filesystem::path temp(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("boneless_mocap_bench_" + std::to_string(::getpid()) + "_" + name);
}

// A generated clip: `points` markers, float storage, 2 analog channels x 10 samples.
const std::filesystem::path& generated_c3d(std::int64_t frames, std::size_t points) {
  static std::map<std::pair<std::int64_t, std::size_t>, std::filesystem::path> made;
  auto& p = made[{frames, points}];
  if (p.empty()) {
    p = temp("gen_" + std::to_string(frames) + "_" + std::to_string(points) + ".c3d");
    C3dWriteSpec s;
    for (std::size_t i = 0; i < points; ++i) s.labels.push_back("M" + std::to_string(i));
    s.analog_channels = 2;
    s.analog_samples_per_frame = 10;
    write_c3d(p, s, frames, [](std::int64_t k, C3dFrame& f) {
      for (std::size_t i = 0; i < f.xyz.size(); ++i)
        f.xyz[i] = Vec3f(static_cast<float>(k % 1000), static_cast<float>(i), 1000.0f + static_cast<float>(k % 7));
    });
    std::atexit([] {
      for (auto& [k, path] : made) std::filesystem::remove(path);
    });
  }
  return p;
}

void c3d_read_all(benchmark::State& state, const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) {
    state.SkipWithError(("missing " + file.string()).c_str());
    return;
  }
  std::int64_t frames = 0;
  C3dFrame f;
  for (auto _ : state) {
    C3dReader r(file);
    for (std::int64_t k = 0; k < r.info().frames; ++k) r.read_frame(k, f);
    frames += r.info().frames;
    benchmark::DoNotOptimize(f.xyz.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(std::filesystem::file_size(file)));
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
}

void BM_C3dReadAll_128analog(benchmark::State& s) { c3d_read_all(s, data("c3d/c3d.org/sample_17/128analogchannels.c3d")); }
void BM_C3dReadAll_PiGFull(benchmark::State& s) { c3d_read_all(s, data("c3d/btkdata/PiG_Motion-FlatFoot-Full.c3d")); }
void BM_C3dReadAll_DecInt(benchmark::State& s) { c3d_read_all(s, data("c3d/c3d.org/sample_04/sub_labels.c3d")); }
void BM_C3dReadAll_Generated(benchmark::State& s) { c3d_read_all(s, generated_c3d(20000, 60)); }
BENCHMARK(BM_C3dReadAll_128analog)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_C3dReadAll_PiGFull)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_C3dReadAll_DecInt)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_C3dReadAll_Generated)->Unit(benchmark::kMillisecond);

// Per-frame cost through the MarkerStream interface: sequential, and random seeks.
void BM_C3dStreamFrame(benchmark::State& state) {
  C3dMarkerStream s(generated_c3d(20000, state.range(0)));
  MarkerFrame f;
  std::mt19937 rng(1);
  std::uniform_int_distribution<std::int64_t> any(0, s.frame_count() - 1);
  std::int64_t k = 0;
  const bool random = state.range(1) != 0;
  for (auto _ : state) {
    s.read(random ? any(rng) : (k++ % s.frame_count()), f);
    benchmark::DoNotOptimize(f.positions.data());
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_C3dStreamFrame)->Args({60, 0})->Args({60, 1})->Args({300, 0})->ArgNames({"points", "random"});

void BM_BvhReadAll(benchmark::State& state) {
  const auto file = data("bvh/cmu-cgspeed/01_01.bvh");
  if (!std::filesystem::exists(file)) {
    state.SkipWithError("missing 01_01.bvh");
    return;
  }
  std::int64_t frames = 0;
  std::vector<double> v;
  std::vector<Vec3d> w;
  const bool fk = state.range(0) != 0;
  for (auto _ : state) {
    BvhReader r(file);
    for (std::int64_t k = 0; k < r.info().frames; ++k) {
      r.read_channels(k, v);
      if (fk) joint_world_positions(r.info(), v, w);
    }
    frames += r.info().frames;
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(std::filesystem::file_size(file)));
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BvhReadAll)->Arg(0)->Arg(1)->ArgName("fk")->Unit(benchmark::kMillisecond);

void BM_BvhOpenIndexOnly(benchmark::State& state) {
  const auto file = data("bvh/cmu-cgspeed/01_01.bvh");
  if (!std::filesystem::exists(file)) {
    state.SkipWithError("missing 01_01.bvh");
    return;
  }
  for (auto _ : state) {
    BvhReader r(file);
    benchmark::DoNotOptimize(r.info().frames);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(std::filesystem::file_size(file)));
}
BENCHMARK(BM_BvhOpenIndexOnly)->Unit(benchmark::kMillisecond);

void BM_BvhStreamFrame(benchmark::State& state) {
  const auto file = data("bvh/cmu-cgspeed/01_01.bvh");
  if (!std::filesystem::exists(file)) {
    state.SkipWithError("missing 01_01.bvh");
    return;
  }
  BvhMarkerStream s(file);
  MarkerFrame f;
  std::int64_t k = 0;
  for (auto _ : state) {
    s.read(k++ % s.frame_count(), f);
    benchmark::DoNotOptimize(f.positions.data());
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BvhStreamFrame);

// Retargeting cost per frame (gap filling window + similarity), 60 bound markers.
void BM_RetargetFrame(benchmark::State& state) {
  C3dMarkerStream s(generated_c3d(20000, 60));
  std::vector<MarkerAnchor> b;
  for (std::size_t i = 0; i < 60; ++i) b.push_back({s.labels()[i], Vec3f(static_cast<float>(i % 7), static_cast<float>(i) * 0.01f, static_cast<float>(i / 7))});
  Retargeter r(s, b);
  RetargetFrame f;
  std::int64_t k = 0;
  for (auto _ : state) {
    r.read(k++ % s.frame_count(), f);
    benchmark::DoNotOptimize(f.targets.data());
  }
}
BENCHMARK(BM_RetargetFrame);

// Streams a 120k-frame clip (60 points, float, 2x10 analog: 125 MB) start to end; reports how
// much the resident set grew while streaming, sampled every 1000 frames (after opening).
void BM_StreamLongClipRss(benchmark::State& state) {
  const auto& file = generated_c3d(120000, 60);
  for (auto _ : state) {
    C3dMarkerStream s(file);
    MarkerFrame f;
    s.read(0, f);
    const long before = rss_kb();
    long peak = before;
    for (std::int64_t k = 0; k < s.frame_count(); ++k) {
      s.read(k, f);
      if (k % 1000 == 0) peak = std::max(peak, rss_kb());
    }
    state.counters["rss_growth_kB"] = static_cast<double>(peak - before);
    state.counters["file_MB"] = static_cast<double>(std::filesystem::file_size(file)) / 1e6;
    state.counters["frames"] = static_cast<double>(s.frame_count());
  }
}
BENCHMARK(BM_StreamLongClipRss)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
