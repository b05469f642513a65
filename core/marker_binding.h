// A motion-capture marker bound to a mesh vertex: the one binding type every stage uses (the
// marker map file, bake, the rig, retargeting, the accuracy harness).
#pragma once

#include <cstdint>
#include <string>

namespace boneless {

struct MarkerBinding {
  std::string name;              // the marker's label (matched against a clip's labels)
  std::uint32_t file_vertex = 0;  // vertex id in the mesh file's own vertex order
  bool operator==(const MarkerBinding&) const = default;
};

}  // namespace boneless
