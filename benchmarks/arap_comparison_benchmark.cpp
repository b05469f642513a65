// Mean-value decode vs CGAL's Surface_mesh_deformation (as-rigid-as-possible, Sorkine & Alexa
// 2007) on the same frames with the same hard constraints: the generated humanoid walking, its
// 40 landmark markers as control vertices, the whole mesh as the region of interest. Both are
// timed per frame (ARAP warm-starts from its previous frame, as a player would) and scored by
// neutral shape metrics against the rest mesh: mean relative edge-length change and mean
// dihedral-angle change (radians). Benchmark-only dependency (libcgal-dev).
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>

#include "benchmarks/arap_deform.h"
#include "solver/decoder.h"
#include "tests/solver/humanoid_scene.h"

namespace boneless {
namespace {

constexpr int kFrames = 60;  // frames of the walk at 30 Hz

struct ShapeMetrics {
  double edge = 0.0, dihedral = 0.0;
};

// Edge-length and dihedral-angle change of `deformed` against `rest` (same triangles).
class ShapeScorer {
 public:
  ShapeScorer(const Mesh& rest) : tris_(rest.triangles) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> first;
    for (std::uint32_t f = 0; f < tris_.size(); ++f)
      for (int k = 0; k < 3; ++k) {
        const auto key = std::minmax(tris_[f][k], tris_[f][(k + 1) % 3]);
        auto [it, inserted] = first.try_emplace({key.first, key.second}, f);
        if (inserted)
          edges_.push_back({key.first, key.second});
        else
          pairs_.push_back({it->second, f});
      }
    rest_ = measure(rest.positions);
  }
  ShapeMetrics score(std::span<const Vec3f> p) const {
    const auto now = measure(p);
    ShapeMetrics m;
    for (std::size_t e = 0; e < edges_.size(); ++e) m.edge += std::abs(now.lengths[e] - rest_.lengths[e]) / rest_.lengths[e];
    for (std::size_t d = 0; d < pairs_.size(); ++d) m.dihedral += std::abs(now.angles[d] - rest_.angles[d]);
    m.edge /= double(edges_.size());
    m.dihedral /= double(pairs_.size());
    return m;
  }

 private:
  struct Raw {
    std::vector<double> lengths, angles;
  };
  Raw measure(std::span<const Vec3f> p) const {
    Raw r;
    for (const auto& [a, b] : edges_) r.lengths.push_back(std::max(1e-12, double((p[a] - p[b]).norm())));
    const auto n = face_normals(p, tris_);
    for (const auto& [f, g] : pairs_) r.angles.push_back(std::acos(std::clamp(double(n[f].dot(n[g])), -1.0, 1.0)));
    return r;
  }
  std::vector<Tri> tris_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges_, pairs_;
  Raw rest_;
};

struct Scene {
  test::HumanoidScene scene;
  std::vector<std::vector<Vec3f>> frames;
  std::unique_ptr<ShapeScorer> scorer;
};

const Scene& scene(std::size_t vertices) {
  static std::map<std::size_t, std::unique_ptr<Scene>> cache;
  auto& s = cache[vertices];
  if (!s) {
    s = std::make_unique<Scene>();
    s->scene = test::make_humanoid_scene(vertices);
    for (int f = 0; f < kFrames; ++f) s->frames.push_back(s->scene.targets(f / 30.0));
    s->scorer = std::make_unique<ShapeScorer>(s->scene.mesh);
  }
  return *s;
}

void report(benchmark::State& state, const ShapeMetrics& sum, int frames, std::size_t vertices) {
  state.counters["vertices"] = double(vertices);
  state.counters["edge_change"] = sum.edge / frames;
  state.counters["dihedral_change"] = sum.dihedral / frames;
}

void BM_MeanValueDecode(benchmark::State& state) {
  const Scene& s = scene(std::size_t(state.range(0)));
  solver::BakeOptions o;
  o.threads = 2;
  auto rig = std::make_shared<const solver::Rig>(solver::bake_rig(s.scene.mesh, s.scene.markers, o));
  solver::DecoderSettings ds;
  ds.threads = unsigned(state.range(1));
  solver::Decoder dec(rig, ds);
  ShapeMetrics sum;
  int frames = 0;
  for (auto _ : state) {
    dec.decode(s.frames[frames % kFrames]);
    state.PauseTiming();
    const ShapeMetrics m = s.scorer->score(dec.positions());
    sum.edge += m.edge;
    sum.dihedral += m.dihedral;
    state.ResumeTiming();
    ++frames;
  }
  report(state, sum, frames, s.scene.mesh.vertex_count());
}

void BM_CgalArap(benchmark::State& state) {
  const Scene& s = scene(std::size_t(state.range(0)));
  const int iterations = int(state.range(1));
  std::vector<Vec3d> rest;
  for (const Vec3f& p : s.scene.mesh.positions) rest.push_back(p.cast<double>());
  std::vector<std::uint32_t> controls;
  for (const auto& m : s.scene.markers) controls.push_back(m.file_vertex);
  std::unique_ptr<bench::ArapDeformer> arap;
  try {
    arap = std::make_unique<bench::ArapDeformer>(rest, s.scene.mesh.triangles, controls);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  std::vector<Vec3f> out(s.scene.mesh.vertex_count());
  ShapeMetrics sum;
  int frames = 0;
  for (auto _ : state) {
    const std::vector<Vec3d> x = arap->deform(s.frames[frames % kFrames], unsigned(iterations));
    state.PauseTiming();
    for (std::size_t v = 0; v < out.size(); ++v) out[v] = x[v].cast<float>();
    const ShapeMetrics m = s.scorer->score(out);
    sum.edge += m.edge;
    sum.dihedral += m.dihedral;
    state.ResumeTiming();
    ++frames;
  }
  report(state, sum, frames, s.scene.mesh.vertex_count());
}

// Args: vertices, threads (mean value) / ARAP iterations per frame (CGAL, one thread).
BENCHMARK(BM_MeanValueDecode)->Args({20000, 1})->Args({20000, 2})->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(kFrames);
BENCHMARK(BM_CgalArap)->Args({20000, 1})->Args({20000, 5})->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(kFrames);

}  // namespace
}  // namespace boneless
