// Wavefront OBJ reading and writing.
//
// Reading: `v`, `vt`, `vn` and `f` records (forms v, v/vt, v//vn, v/vt/vn; negative indices
// count back from the last record defined so far). The Mesh has one vertex per distinct
// (v, vt, vn) triple: Mesh vertex i < (number of `v` records) is the file's i-th `v` with the
// first vt/vn it was used with (so the file's vertex order is kept and unreferenced vertices
// stay), and each further triple that shares a `v` at a UV or normal seam is appended after
// them, in order of first use. N-gons are triangulated (fan, or ear clipping when concave).
// UVs are converted to the glTF convention: u unchanged, v_mesh = 1 - v_obj. Where some
// faces have vt (vn) and others not, corners without one get (0, 0) (a zero normal).
// `g` and `o` records become face labels (label_names in order of first use; faces before
// the first group are labelled "default"); a file without groups has no labels.
// `mtllib` + the first `usemtl` set base_color_texture to that material's map_Kd (relative to
// the OBJ file) when the .mtl file is readable; otherwise a warning is recorded.
// Other records (s, l, p, usemap...) are ignored.
// Errors: InputError naming the file and "line N" (bad number, index out of range, face
// with fewer than three corners, ...). Faces whose corners repeat a `v` are dropped and
// counted in stats->degenerate_faces.
//
// Writing: one `v` per Mesh vertex (positions duplicated at seams), `vt` (v flipped back)
// and `vn` when present, `g` records when face labels are present, and faces v/vt/vn,
// so that reading the file back gives the same Mesh. Numbers are written in the shortest
// form that reads back to the same float.
#pragma once

#include <filesystem>
#include <string_view>

#include "core/mesh.h"
#include "meshio/mesh_file_stats.h"

namespace boneless {

// Reads an OBJ file (see above). `stats`, when non-null, receives the file's own counts.
Mesh read_obj(const std::filesystem::path& path, MeshFileStats* stats = nullptr);

// Parses OBJ text already in memory; `name` is used in error messages and `folder` to find
// material files (empty: none are read).
Mesh parse_obj(std::string_view text, const std::string& name, const std::filesystem::path& folder,
               MeshFileStats* stats = nullptr);

// Writes `mesh` as OBJ through write_file_atomically. Throws InputError on I/O failure.
void write_obj(const Mesh& mesh, const std::filesystem::path& path);

}  // namespace boneless
