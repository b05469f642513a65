// What a mesh reader saw in the file besides the Mesh itself: how many vertex records and
// polygons the file had (before seams were split and n-gons triangulated), which file vertex
// each Mesh vertex came from, and what it dropped. Tests compare these with MANIFEST figures;
// tools print the warnings.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace boneless {

struct MeshFileStats {
  // Vertex records in the file (OBJ `v` lines, PLY/OFF vertices, glTF POSITION entries).
  std::size_t file_vertices = 0;
  // Per Mesh vertex: the file vertex record it was made from. The identity for PLY/OFF/glTF;
  // for OBJ, vertices split at seams (one Mesh vertex per distinct v/vt/vn triple) map
  // back to their `v` record. Connectivity over these indices is the file's own.
  std::vector<std::uint32_t> file_vertex_of;
  // Faces in the file (before triangulation), degenerate ones included, and how many had
  // each corner count (3 -> triangles, 4 -> quads...).
  std::size_t file_faces = 0;
  std::map<std::size_t, std::size_t> face_sizes;
  // Faces dropped because fewer than three distinct corners remained after removing
  // repeated consecutive corners, or a corner repeated non-consecutively.
  std::size_t degenerate_faces = 0;
  // Human-readable notes ("12 faces with a repeated vertex dropped", "material file
  // 'x.mtl' not found"). Never errors: those throw.
  std::vector<std::string> warnings;

  // For formats whose Mesh vertices are the file's records one to one (PLY, OFF, glTF).
  void set_identity_vertex_map(std::size_t vertex_count) {
    file_vertices = vertex_count;
    file_vertex_of.resize(vertex_count);
    for (std::size_t i = 0; i < vertex_count; ++i) file_vertex_of[i] = std::uint32_t(i);
  }
};

}  // namespace boneless
