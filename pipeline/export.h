// `boneless export` and the Python bindings' export(): a decoded clip, or a glTF character's own
// skinning animation, written as an animated-mesh file (runtime/animation_writer.h) or as an OBJ
// sequence (frames_%05d.obj). The extension picks the format.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "pipeline/playback.h"

namespace boneless::pipeline {

struct ExportRequest {
  PlaybackRequest playback;        // rig, clip, --frames, --scale, --up, --threads, --fps
  std::filesystem::path output;    // anim.pc2 | .mdd | .usda | .glb | frames_%05d.obj
  std::size_t keys = 0;            // glTF: key frames (0 = every frame)
  bool step = false;               // glTF weights interpolation STEP
  std::function<void(double)> progress;  // fraction done (0..1), from the calling thread
};

struct ExportResult {
  std::size_t frames = 0, vertices = 0;
  std::size_t fell_back = 0;                    // frames that kept the last good pose
  double fps = 0;
  std::vector<std::filesystem::path> side_files;  // rest mesh beside a PC2/MDD, USD's texture
  std::vector<std::string> warnings;            // the clip's and the reader's warnings (not printed)
};

// Decodes the clip onto the rig and writes every output frame. PC2 and MDD keep the rig mesh's own
// frame (a .obj rest mesh is written beside them for the cache to deform); USD and glTF turn the
// clip's up to +Y, as both formats expect. Throws InputError for a bad output name, rig, clip or
// option, or an I/O failure; the target is untouched then.
ExportResult export_clip(const ExportRequest& request);

struct SkinnedExportRequest {
  std::filesystem::path gltf;      // skinned, animated .glb/.gltf
  int animation = 0;
  double fps = 30.0;               // samples per second, first key to last inclusive
  std::filesystem::path output;
  std::size_t keys = 0;
  bool step = false;
  std::function<void(double)> progress;
};

// The glTF character's own linear-blend skinning (eval/gltf_skinning.h, every mesh of the scene)
// sampled at `fps`: the accuracy harness's ground truth, for comparing in a DCC tool. Throws
// InputError for a file without a skinned mesh or animation, a bad animation index or output.
ExportResult export_skinned(const SkinnedExportRequest& request);

}  // namespace boneless::pipeline
