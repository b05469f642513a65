// Time of the whole cross-parameterization (layout, parameterization, smoothing, maps,
// compatible remeshing) for a pair of ~10K-triangle meshes: a capsule (10,240 triangles) bent
// one way and bulged another, with 12 features, and, when
// ../shared/data is present, SHREC'07 animals 384 -> 391 (9,420 and 8,626 triangles) with 11
// landmarks. Issue 16's bar: at or under 5 s on 2 cores.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>

#include "assets/shapes.h"
#include "meshio/mesh_io.h"
#include "offline/crossparam/crossparam.h"

namespace {

using namespace boneless;

void run(benchmark::State& state, const Mesh& a, const Mesh& b, const std::vector<crossparam::FeaturePair>& pairs) {
  crossparam::Options o;
  o.remesh = state.range(0) != 0;
  for (auto _ : state) {
    auto r = crossparam::cross_parameterize(a, b, pairs, o, {"a", "b"});
    benchmark::DoNotOptimize(r.a_to_b.data());
    for (const auto& [stage, s] : r.report.seconds) state.counters[stage] = s;
  }
  state.counters["triangles_a"] = double(a.triangle_count());
  state.counters["triangles_b"] = double(b.triangle_count());
}

void BM_CrossparamCapsules(benchmark::State& state) {
  Mesh a = make_capsule(0.3f, 2.0f, 64, 40, 20), b = a;
  for (Vec3f& p : a.positions) p = Vec3f(p.x() + 0.3f * p.y() * p.y(), p.y(), p.z());
  for (Vec3f& p : b.positions) p = Vec3f(p.x() * (1 + 0.5f * std::sin(3 * p.y())), p.y(), p.z());
  std::vector<crossparam::FeaturePair> pairs;
  for (std::uint32_t k = 0; k < 12; ++k) {
    const std::uint32_t v = std::uint32_t((k * 2 + 1) * a.vertex_count() / 24);
    pairs.push_back({v, v});
  }
  run(state, a, b, pairs);
}
BENCHMARK(BM_CrossparamCapsules)->Arg(1)->Arg(0)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(2);

void BM_CrossparamShrec(benchmark::State& state) {
  const auto dir = std::filesystem::path(BONELESS_DEFAULT_DATA_DIR) / "maps/shrec07-fourleg";
  if (!std::filesystem::exists(dir / "384.off")) {
    state.SkipWithError("no shared data");
    return;
  }
  const Mesh a = read_mesh(dir / "384.off"), b = read_mesh(dir / "391.off");
  const auto lm = crossparam::read_features_vts(dir / "384.vts", dir / "391.vts");
  std::vector<crossparam::FeaturePair> pairs;
  for (std::size_t k = 0; k < lm.size(); k += 2) pairs.push_back(lm[k]);
  run(state, a, b, pairs);
}
BENCHMARK(BM_CrossparamShrec)->Arg(1)->Arg(0)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(2);

}  // namespace
