// Bake as a user runs it: a mesh file and a marker map file in, a rig file out. Picks the face
// group to bake, remaps the markers onto it, embeds a texture file that sits beside the mesh,
// and carries the marker map's up axis and alignment frame into the rig (dissertation chapter 6
// for the hierarchy itself: solver/rig.h).
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "solver/rig.h"

namespace boneless::pipeline {

struct BakeRequest {
  std::filesystem::path mesh, markers, output;
  // The face group to bake: `group` when set, else a group named "body" when the mesh has one
  // (MakeHuman files carry helper geometry beside the body), else the whole mesh; all_groups
  // bakes the whole mesh whatever its groups.
  std::string group;
  bool all_groups = false;
  double opt_level = 0.03;  // optimisation level, as a fraction of the vertices, in (0, 1]
  unsigned threads = 0;     // 0: all cores
  std::function<void(double)> progress;  // fraction done, from the bake's own progress
};

struct BakeResult {
  solver::Rig rig;
  std::size_t file_vertices = 0;  // the mesh file's vertex count
  std::string group;              // the face group baked, or "" for the whole mesh
  std::size_t bytes = 0;          // size of the rig file written
  std::vector<std::string> warnings;  // e.g. a texture file that could not be read
};

// Bakes and writes the rig atomically. Throws InputError naming the file and the reason for a
// bad mesh or marker map, a marker off the baked group, an unknown --group, or an --opt-level
// outside (0, 1]; nothing is written then.
BakeResult bake(const BakeRequest& request);

}  // namespace boneless::pipeline
