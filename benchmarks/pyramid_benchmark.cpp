// Pyramid-coordinate editing (dissertation chapter 5, Table 5.1: camel 3 s with 10 control
// vertices, feline 161 s with 9, on a P4 2.4 GHz) against ARAP and the mean-value rig on the
// same edits, every figure a whole edit: setup (rings, coordinates, factorisation; ARAP's
// factorisation; the rig's bake) plus the solve.
// Meshes: meshes/cgal/camel.off (9770 vertices: the chapter's camel had 4884 faces) and
// meshes/common-3d-test-models/horse.ply (48K vertices, about the feline's 49,864). Handles:
// the marker suggester's on the rest mesh; the edit turns the handles on the upper half by 25
// degrees about the x axis through the centre (a neck-and-head swing).
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>

#include "core/mesh.h"
#include "eval/arap_baseline.h"
#include "meshio/mesh_io.h"
#include "offline/markers/marker_suggest.h"
#include "offline/pyramid/pyramid_solve.h"
#include "solver/decoder.h"
#include "solver/rig.h"

namespace {

using namespace boneless;

std::filesystem::path data_file(const std::string& relative) {
  const char* env = std::getenv("BONELESS_DATA");
  return std::filesystem::path(env && *env ? env : BONELESS_DEFAULT_DATA_DIR) / relative;
}

struct Edit {
  Mesh mesh;
  WeldedMesh welded;
  std::vector<Vec3d> rest;
  std::vector<std::uint32_t> handles;  // welded ids
  std::vector<Vec3d> targets;
};

const Edit* load_edit(const std::string& relative, std::size_t handle_count) {
  static std::map<std::string, std::unique_ptr<Edit>> cache;
  const std::string key = relative + "#" + std::to_string(handle_count);
  if (auto it = cache.find(key); it != cache.end()) return it->second.get();
  const std::filesystem::path path = data_file(relative);
  if (!std::filesystem::exists(path)) return nullptr;
  auto e = std::make_unique<Edit>();
  e->mesh = read_mesh(path);
  e->welded = weld(e->mesh);
  for (const Vec3f& p : e->welded.positions) e->rest.push_back(p.cast<double>());
  markers::SuggestOptions options;
  options.count = handle_count;
  e->handles = markers::suggest_marker_vertices(e->welded.positions, e->welded.triangles, options);
  const BoundingBox box = bounding_box(e->welded.positions);
  const Vec3d centre = box.center().cast<double>();
  const Mat3d turn = Eigen::AngleAxisd(25.0 * 3.14159265358979 / 180.0, Vec3d::UnitX()).toRotationMatrix();
  for (std::uint32_t h : e->handles) {
    const Vec3d p = e->rest[h];
    e->targets.push_back(p.z() > centre.z() ? Vec3d(centre + turn * (p - centre)) : p);
  }
  return (cache[key] = std::move(e)).get();
}

void BM_PyramidEdit(benchmark::State& state, const std::string& relative, std::size_t handles) {
  const Edit* e = load_edit(relative, handles);
  if (!e) {
    state.SkipWithError(("data not found: " + data_file(relative).string()).c_str());
    return;
  }
  int rounds = 0;
  double residual = 0;
  for (auto _ : state) {
    pyramid::Solver solver(e->rest, e->welded.triangles, e->handles);
    pyramid::SolveReport report;
    benchmark::DoNotOptimize(solver.solve(e->targets, {}, {}, &report));
    rounds = report.iterations;
    residual = report.residual.back();
  }
  state.counters["vertices"] = double(e->rest.size());
  state.counters["rounds"] = rounds;
  state.counters["residual"] = residual;
}

void BM_ArapEdit(benchmark::State& state, const std::string& relative, std::size_t handles) {
  const Edit* e = load_edit(relative, handles);
  if (!e) {
    state.SkipWithError(("data not found: " + data_file(relative).string()).c_str());
    return;
  }
  int iterations = 0;
  for (auto _ : state) {
    eval::ArapDeformer arap(e->rest, e->welded.triangles, e->handles);
    eval::ArapReport report;
    benchmark::DoNotOptimize(arap.deform(e->targets, 100, 1e-4, &report));
    iterations = report.iterations;
  }
  state.counters["vertices"] = double(e->rest.size());
  state.counters["iterations"] = iterations;
}

void BM_MeanValueEdit(benchmark::State& state, const std::string& relative, std::size_t handles) {
  const Edit* e = load_edit(relative, handles);
  if (!e) {
    state.SkipWithError(("data not found: " + data_file(relative).string()).c_str());
    return;
  }
  std::vector<MarkerBinding> markers;
  std::vector<Vec3f> targets;
  for (std::size_t k = 0; k < e->handles.size(); ++k) {
    markers.push_back({"H" + std::to_string(k), e->welded.map.welded_to_file[e->handles[k]]});
    targets.push_back(e->targets[k].cast<float>());
  }
  for (auto _ : state) {
    solver::BakeOptions bake;
    bake.threads = 1;
    auto rig = std::make_shared<const solver::Rig>(solver::bake_rig(e->mesh, markers, bake));
    solver::Decoder decoder(rig, {});
    benchmark::DoNotOptimize(decoder.decode(targets));
  }
  state.counters["vertices"] = double(e->rest.size());
}

const std::string kCamel = "meshes/cgal/camel.off";
const std::string kHorse = "meshes/common-3d-test-models/horse.ply";

BENCHMARK_CAPTURE(BM_PyramidEdit, camel_10, kCamel, 10)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK_CAPTURE(BM_PyramidEdit, camel_16, kCamel, 16)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK_CAPTURE(BM_ArapEdit, camel_10, kCamel, 10)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK_CAPTURE(BM_MeanValueEdit, camel_10, kCamel, 10)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK_CAPTURE(BM_PyramidEdit, horse_48k_9, kHorse, 9)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_ArapEdit, horse_48k_9, kHorse, 9)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
