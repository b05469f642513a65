// The MakeHuman base mesh's "body" face group as a mesh of its own (its helper geometry left
// out, as `boneless bake` does by default), shared by the real-data mapping tests. Empty when
// the mesh has no such group.
#pragma once

#include "core/mesh.h"

namespace boneless::test {

inline Mesh makehuman_body(const Mesh& m) {
  const std::uint32_t label = find_face_label(m, "body");
  if (label == kInvalidIndex) return Mesh{};
  std::vector<std::uint32_t> part_to_file;
  return face_label_part(m, label, part_to_file);
}

}  // namespace boneless::test
