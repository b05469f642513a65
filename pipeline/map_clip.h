// `map` as a user runs it: a mesh file and a mocap clip in, a marker map out. Reads the clip's
// frame(s), aligns the markers onto the mesh and snaps each to a vertex (offline/markers), keeps
// the best of --scan frames, and records in the map the mesh's up axis and the frame it was fitted
// on, so playback aligns the clip on that same frame without a flag.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "meshio/marker_map.h"
#include "offline/markers/marker_mapping.h"

namespace boneless::pipeline {

struct MapRequest {
  std::filesystem::path mesh, clip, output, png;
  std::string mesh_up = "+y";  // the mesh's up axis
  std::string mesh_front;      // the direction the mesh's character faces ("": +z, unchecked when z is up)
  std::string clip_up;         // the clip's up axis ("": detected)
  std::string group;           // face group to map onto ("": one named "body", else everything)
  std::int64_t frame = -1;     // frame to fit (-1: the first with every marker valid)
  int scan = 0;                // > 0: also try this many evenly spaced complete frames, keep the best
  double too_far = 0.05;       // flag distance, fraction of height
  int headings = 12;
  bool icp = true, icp_scale = false;
  std::function<void(double)> scan_progress;  // fraction of the scan done
};

struct MapReport {
  markers::MappingResult result;  // the fit that was kept
  MarkerMap map;                  // as written
  std::int64_t frame = 0;         // the frame it was fitted on
  std::int64_t default_frame = -1;  // the first complete frame (the player's own default)
  std::string group;              // the face group mapped onto, or ""
  bool markers_are_joints = false;  // a BVH skeleton: points inside the body
  std::vector<std::string> notes;   // things the user should know (printed by the CLI)
};

// Maps and writes the marker map (and the preview PNG when asked) atomically. Throws InputError
// naming the file or the option for a bad mesh, clip or option.
MapReport map_clip(const MapRequest& request);

}  // namespace boneless::pipeline
