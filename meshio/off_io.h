// Object File Format (OFF) reading.
//
// ASCII headers OFF, COFF, NOFF, CNOFF, STOFF, STCOFF, STNOFF, STCNOFF (prefixes in the
// order ST, C, N): vertices are x y z [nx ny nz when N] [colour when C: 3 or 4 values,
// ignored] [s t when ST]; one vertex per line. Faces are "n i1 ... in [colour]", one per
// line, n-gons triangulated. '#' starts a comment anywhere. The edge count is ignored.
// Binary: "OFF BINARY" followed by int32 V, F, E, V x 3 float32, then per face int32 n and n
// int32 indices (the pmp-library layout; an extra int32 colour count of 0 per face, as
// written by Geomview, is accepted). Byte order is detected from the counts (little-endian
// preferred).
// Normals (N) are kept as Mesh normals; ST texture coordinates become UVs with v flipped
// (v_mesh = 1 - t) as for OBJ.
// Errors: InputError with "line N" (ASCII) or "byte N" (binary): counts that cannot fit in
// the file, truncation ("file ends after 2 of 6 vertices declared in the header"), indices
// out of range, faces with fewer than 3 corners. Faces repeating a vertex are dropped and
// counted in stats->degenerate_faces.
#pragma once

#include <filesystem>
#include <string_view>

#include "core/mesh.h"
#include "meshio/mesh_file_stats.h"

namespace boneless {

Mesh read_off(const std::filesystem::path& path, MeshFileStats* stats = nullptr);

// Parses OFF bytes already in memory; `name` is used in error messages.
Mesh parse_off(std::string_view bytes, const std::string& name, MeshFileStats* stats = nullptr);

}  // namespace boneless
