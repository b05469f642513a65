// Stanford PLY reading (ascii, binary_little_endian, binary_big_endian) and writing (binary
// little-endian).
//
// Reading: any scalar property type (char/int8, uchar/uint8, short/int16, ushort/uint16,
// int/int32, uint/uint32, float/float32, double/float64) and list property with any count
// and index type. Element "vertex" gives x, y, z, optionally nx, ny, nz (normals) and
// u/v, s/t or texture_u/texture_v (UVs, v flipped to the glTF convention: v_mesh = 1 - v);
// element "face" gives the list "vertex_indices" or "vertex_index", n-gons triangulated.
// Every other element (edges, Cyberware range_grid, materials...) and property is read past
// and ignored. A file with vertices and no face element is a point set (no triangles).
// Errors: InputError with "line N" (header, ascii body) or "byte N" (binary body): unknown
// types, counts that cannot fit in the file, truncation ("file ends after 2 of 6 vertices
// declared in the header"), indices out of range, faces with fewer than 3 corners. Faces
// repeating a vertex are dropped and counted in stats->degenerate_faces.
//
// Writing: binary little-endian; float x y z, float nx ny nz and float u v (v flipped back)
// when present; face list uchar uint vertex_indices.
#pragma once

#include <filesystem>
#include <string_view>

#include "core/mesh.h"
#include "meshio/mesh_file_stats.h"

namespace boneless {

Mesh read_ply(const std::filesystem::path& path, MeshFileStats* stats = nullptr);

// Parses PLY bytes already in memory; `name` is used in error messages.
Mesh parse_ply(std::string_view bytes, const std::string& name, MeshFileStats* stats = nullptr);

// Writes `mesh` as binary little-endian PLY through write_file_atomically.
void write_ply(const Mesh& mesh, const std::filesystem::path& path);

}  // namespace boneless
