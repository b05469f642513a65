// The bundled default's files. The default demo is a real character and a real capture bundled in
// assets/demo (see assets/NOTICE): the MakeHuman base body (CC0) and CMU 85_02 (41 Vicon markers,
// 120 Hz), with the marker map `boneless map` made for them; the rig is baked from them. The
// generated demo (tests, --generated) is a humanoid, its marker map and a procedural walk written
// as a real C3D file (the same path a user's clip takes). Neither needs shared data.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>

namespace boneless::pipeline {

struct DemoFiles {
  std::filesystem::path mesh, markers, clip, rig;
  std::size_t vertices = 0, marker_count = 0;
  double frames = 0, rate = 0;
};

// Writes humanoid.glb, humanoid.markers.json, walk.c3d and humanoid.rig into `dir` (created).
// Throws InputError for vertices outside 5000..200000 or seconds outside (0, 600].
DemoFiles prepare_demo(const std::filesystem::path& dir, std::size_t vertices, double seconds, double rate,
                       const std::function<void(double)>& bake_progress = {});

// Where the bundled assets are: $BONELESS_ASSETS when set, else the checkout's assets/ (compiled in).
std::filesystem::path bundled_assets_dir();

// Bakes the bundled character (assets/demo/makehuman_base.obj, its "body" group, with
// makehuman_85_02.markers.json) into dir/makehuman.rig; the clip is assets/demo/85_02.c3d.
// Throws InputError naming the missing file when the bundle is incomplete.
DemoFiles prepare_bundled_demo(const std::filesystem::path& dir, const std::filesystem::path& assets,
                               const std::function<void(double)>& bake_progress = {});

}  // namespace boneless::pipeline
