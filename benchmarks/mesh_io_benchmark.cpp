// Load throughput (MB/s of file bytes) of the largest staged meshes, one benchmark per file
// and format. Files come from $BONELESS_DATA or the configured ../shared/data; a missing
// file is skipped with its path.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

#include "core/error.h"
#include "meshio/gltf_io.h"
#include "meshio/mesh_io.h"

namespace {

std::filesystem::path data_file(const char* relative) {
  const char* env = std::getenv("BONELESS_DATA");
  const std::filesystem::path dir = env && *env ? std::filesystem::path(env) : std::filesystem::path(BONELESS_DEFAULT_DATA_DIR);
  return dir / relative;
}

void BM_ReadMesh(benchmark::State& state, const char* relative) {
  const std::filesystem::path path = data_file(relative);
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) {
    state.SkipWithError(("real data not found: " + path.string() + " (set BONELESS_DATA)").c_str());
    return;
  }
  std::size_t triangles = 0;
  for (auto _ : state) {
    const boneless::Mesh m = boneless::read_mesh(path);
    triangles = m.triangle_count();
    benchmark::DoNotOptimize(m.positions.data());
  }
  state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(size));
  state.counters["triangles"] = double(triangles);
  state.counters["MB"] = double(size) / 1e6;
}

void BM_ReadGltfScene(benchmark::State& state, const char* relative) {
  const std::filesystem::path path = data_file(relative);
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) {
    state.SkipWithError(("real data not found: " + path.string()).c_str());
    return;
  }
  for (auto _ : state) {
    const boneless::GltfAsset a = boneless::read_gltf(path);
    benchmark::DoNotOptimize(a.mesh.positions.data());
  }
  state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(size));
}

BENCHMARK_CAPTURE(BM_ReadMesh, horse_ply_binary, "meshes/common-3d-test-models/horse.ply")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReadMesh, bun_zipper_ply_ascii, "scans/stanford-bunny/reconstruction/bun_zipper.ply")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReadMesh, armadillo_off, "meshes/cgal/armadillo.off")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReadMesh, fairing_cross_off_binary, "meshes/pmp/fairing-cross.off")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReadMesh, bun000_meshlab_obj, "scans/stanford-bunny/bun000_meshlab.obj")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReadMesh, makehuman_base_obj, "human/makehuman_base.obj")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReadMesh, man_off, "meshes/cgal/man.off")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReadGltfScene, cesium_man_glb, "gltf/CesiumMan.glb")->Unit(benchmark::kMillisecond);

}  // namespace
