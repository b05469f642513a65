// Renderer and player costs at 1280x720 on whatever Vulkan device exists (lavapipe in CI).
//   BM_RenderFrame/<triangles>/<normals: 0 CPU, 1 compute shader>/<read-back copy>: one draw()
//     per iteration (positions rewritten, normals recomputed, Blinn-Phong + ground + contact
//     shadow), 2 frames in flight; time per frame = throughput. Read-back 1 adds the copy of
//     every frame to host memory (what video output pays).
//   BM_CpuNormals/<vertices>/<threads>: the thread-pool normals alone.
//   BM_PlayerSynthetic/<vertices>: the player loop end to end on a humanoid deformed by the
//     synthetic source (stand-in for stream + decode), as fast as possible, window-less.
// Run: build/benchmarks/runtime_benchmark --benchmark_filter=... (each case takes a few seconds).
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include "assets/shapes.h"
#include "core/thread_pool.h"
#include "runtime/normals.h"
#include "runtime/player.h"
#include "runtime/renderer.h"
#include "runtime/synthetic_source.h"

namespace boneless::runtime {
namespace {

// Capsules with about 10K, 100K and 1M triangles.
Mesh mesh_with_triangles(std::int64_t triangles) {
  if (triangles <= 10000) return make_capsule(0.3f, 1.4f, 50, 80, 10);
  if (triangles <= 100000) return make_capsule(0.3f, 1.4f, 160, 290, 8);
  return make_capsule(0.3f, 1.4f, 500, 980, 10);
}

void BM_RenderFrame(benchmark::State& state) {
  const Mesh mesh = mesh_with_triangles(state.range(0));
  RendererOptions o;
  o.normals = state.range(1) ? NormalsMode::kCompute : NormalsMode::kCpu;
  o.readback = state.range(2) != 0;
  o.cull_closed = state.range(3) != 0;  // the capsules are closed: back faces culled
  std::unique_ptr<Renderer> r;
  try {
    r = Renderer::create(RenderTarget::kOffscreen, 1280, 720, o);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  r->set_mesh(mesh.vertex_count(), mesh.triangles, {}, {});
  const Camera cam = Camera::framing(bounding_box(mesh.positions));
  std::vector<Vec3f> pos = mesh.positions;
  double normals_ms = 0;
  int frame = 0;
  for (auto _ : state) {
    const float dx = 0.01f * std::sin(0.1f * frame++);
    for (std::size_t i = 0; i < pos.size(); i += 97) pos[i].x() = mesh.positions[i].x() + dx;
    normals_ms += r->draw(pos, {}, cam).normals_ms;
  }
  r->finish();
  state.counters["triangles"] = static_cast<double>(mesh.triangle_count());
  state.counters["vertices"] = static_cast<double>(mesh.vertex_count());
  state.counters["normals_ms"] = normals_ms / std::max(frame, 1);
}
// Args: triangles, compute-shader normals, read-back, back faces culled.
BENCHMARK(BM_RenderFrame)
    ->ArgsProduct({{10000, 100000}, {0, 1}, {0}, {1}})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0)
    ->UseRealTime();
BENCHMARK(BM_RenderFrame)->ArgsProduct({{100000}, {0}, {0}, {0}})->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK(BM_RenderFrame)->ArgsProduct({{10000}, {0}, {1}, {1}})->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK(BM_RenderFrame)->ArgsProduct({{1000000}, {0, 1}, {0}, {1}})->Unit(benchmark::kMillisecond)->Iterations(12)->UseRealTime();

void BM_CpuNormals(benchmark::State& state) {
  const Mesh mesh = make_humanoid(static_cast<std::size_t>(state.range(0)));
  VertexNormals normals;
  normals.set_topology(mesh.vertex_count(), mesh.triangles);
  ThreadPool pool(static_cast<unsigned>(state.range(1)));
  std::vector<float> out(mesh.vertex_count() * 6);
  for (auto _ : state) {
    normals.compute_interleaved(mesh.positions, out.data(), pool);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["vertices"] = static_cast<double>(mesh.vertex_count());
}
BENCHMARK(BM_CpuNormals)->ArgsProduct({{50000, 100000}, {1, 2}})->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PlayerSynthetic(benchmark::State& state) {
  WavingSource source(make_humanoid(static_cast<std::size_t>(state.range(0))), 120, 30.0);
  RendererOptions o;
  std::unique_ptr<Renderer> r;
  try {
    r = Renderer::create(RenderTarget::kOffscreen, 1280, 720, o);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  r->set_mesh(source.rest().vertex_count(), source.rest().triangles, {}, {});
  PlaybackSummary s;
  for (auto _ : state) {
    PlayerOptions po;
    po.real_time = false;
    Player player(*r, source, po);
    s = player.run();
  }
  state.counters["vertices"] = static_cast<double>(source.rest().vertex_count());
  state.counters["frame_ms"] = s.total_ms.mean;
  state.counters["source_ms"] = s.source_ms.mean;
  state.counters["wait_ms"] = s.wait_ms.mean;
  state.counters["normals_ms"] = s.normals_ms.mean;
  state.counters["render_ms"] = s.render_ms.mean;
  state.counters["fps"] = s.total_ms.mean > 0 ? 1000.0 / s.total_ms.mean : 0;
}
BENCHMARK(BM_PlayerSynthetic)->Arg(50000)->Arg(100000)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

}  // namespace
}  // namespace boneless::runtime
