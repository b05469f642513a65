// The MakeHuman base mesh's "body" face group as a mesh of its own (its helper geometry left
// out), shared by the real-data mapping tests.
#pragma once

#include "core/mesh.h"

namespace boneless::test {

inline Mesh makehuman_body(const Mesh& m) {
  std::uint32_t label = kInvalidIndex;
  for (std::uint32_t l = 0; l < m.label_names.size(); ++l)
    if (m.label_names[l] == "body") label = l;
  Mesh out;
  if (label == kInvalidIndex) return out;
  std::vector<std::uint32_t> remap(m.vertex_count(), kInvalidIndex);
  for (std::size_t f = 0; f < m.triangles.size(); ++f) {
    if (m.face_labels.empty() || m.face_labels[f] != label) continue;
    Tri t;
    for (int k = 0; k < 3; ++k) {
      std::uint32_t& r = remap[m.triangles[f][k]];
      if (r == kInvalidIndex) r = std::uint32_t(out.positions.size()), out.positions.push_back(m.positions[m.triangles[f][k]]);
      t[k] = r;
    }
    out.triangles.push_back(t);
  }
  return out;
}

}  // namespace boneless::test
