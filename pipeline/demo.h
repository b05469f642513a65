// The bundled default's files: a generated humanoid, its marker map, a procedural walk written as
// a real C3D file (the same path a user's clip takes), and the rig baked from them. Needs nothing
// from shared data.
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

}  // namespace boneless::pipeline
