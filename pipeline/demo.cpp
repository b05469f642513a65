#include "pipeline/demo.h"

#include <cstdlib>

#include "assets/humanoid.h"
#include "assets/shapes.h"
#include "core/error.h"
#include "meshio/marker_map.h"
#include "meshio/mesh_io.h"
#include "mocap_io/c3d_writer.h"
#include "mocap_io/marker_stream.h"
#include "pipeline/bake.h"
#include "solver/rig.h"
#include "solver/rig_file.h"

namespace boneless::pipeline {
namespace {

// The walk's 40 landmark markers in millimetres, Y up, as a capture system would write them.
void write_walk_c3d(const std::filesystem::path& path, double seconds, double rate) {
  mocap::C3dWriteSpec spec;
  spec.rate = rate;
  spec.units = "mm";
  spec.storage = mocap::C3dStorage::kFloat;
  for (const HumanoidLandmark& m : humanoid_landmark_points()) spec.labels.push_back(m.name);
  const std::int64_t frames = std::int64_t(seconds * rate);
  mocap::write_c3d(path, spec, frames, [&](std::int64_t k, mocap::C3dFrame& f) {
    std::vector<Vec3f> markers = humanoid_walk_markers(double(k) / rate);
    f.xyz.resize(markers.size());
    f.valid.assign(markers.size(), 1);
    for (std::size_t i = 0; i < markers.size(); ++i) f.xyz[i] = markers[i] * 1000.0f;
  });
}

}  // namespace

DemoFiles prepare_demo(const std::filesystem::path& dir, std::size_t vertices, double seconds, double rate,
                       const std::function<void(double)>& bake_progress) {
  if (vertices < 5000 || vertices > 200000) throw InputError("--vertices", "", "the humanoid takes 5000 to 200000 vertices");
  if (!(seconds > 0 && seconds <= 600)) throw InputError("--seconds", "", "must be in (0, 600]");
  std::filesystem::create_directories(dir);
  DemoFiles f{dir / "humanoid.glb", dir / "humanoid.markers.json", dir / "walk.c3d", dir / "humanoid.rig"};
  const Mesh mesh = make_humanoid(vertices);
  write_mesh(mesh, f.mesh);
  MarkerMap map;
  for (auto& [name, v] : humanoid_landmarks(mesh)) map.markers.push_back({name, v});
  write_marker_map(map, f.markers);
  write_walk_c3d(f.clip, seconds, rate);
  solver::BakeOptions bake;
  bake.progress = bake_progress;
  solver::save_rig(solver::bake_rig(mesh, map.markers, bake, f.mesh.string()), f.rig);
  f.vertices = mesh.vertex_count();
  f.marker_count = map.markers.size();
  f.frames = double(std::int64_t(seconds * rate));
  f.rate = rate;
  return f;
}

std::filesystem::path bundled_assets_dir() {
  if (const char* env = std::getenv("BONELESS_ASSETS"); env && *env) return env;
  return BONELESS_ASSETS_DIR;
}

DemoFiles prepare_bundled_demo(const std::filesystem::path& dir, const std::filesystem::path& assets,
                               const std::function<void(double)>& bake_progress) {
  const std::filesystem::path demo = assets / "demo";
  DemoFiles f{demo / "makehuman_base.obj", demo / "makehuman_85_02.markers.json", demo / "85_02.c3d", dir / "makehuman.rig"};
  for (const auto& p : {f.mesh, f.markers, f.clip})
    if (!std::filesystem::is_regular_file(p))
      throw InputError(p.string(), "", "the bundled demo file is missing (set BONELESS_ASSETS to the checkout's assets/ folder)");
  std::filesystem::create_directories(dir);
  BakeRequest bake;
  bake.mesh = f.mesh;
  bake.markers = f.markers;
  bake.output = f.rig;
  bake.progress = bake_progress;
  const BakeResult baked = pipeline::bake(bake);
  f.vertices = baked.rig.mesh.positions.size();
  f.marker_count = baked.rig.marker_count();
  auto clip = mocap::open_marker_stream(f.clip);
  f.frames = double(clip->frame_count());
  f.rate = clip->rate();
  return f;
}

}  // namespace boneless::pipeline
