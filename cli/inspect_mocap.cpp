// `boneless inspect FILE.c3d|FILE.bvh [--json] [--frames A:B]` (issue 4).
#include "cli/inspect_mocap.h"

#include <iostream>

#include "cli/command.h"
#include "mocap_io/inspect.h"

namespace boneless::cli {

bool is_mocap_path(const std::filesystem::path& path) { return mocap::is_motion_file(path); }

int inspect_mocap(const std::filesystem::path& file, bool json, const std::string& frames) {
  if (json) std::cout << mocap::inspect_json(file, frames).dump(2) << "\n";
  else std::cout << mocap::inspect_text(file, frames);
  std::cout.flush();
  return kExitOk;
}

}  // namespace boneless::cli
