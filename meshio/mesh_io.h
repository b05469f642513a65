// Reading and writing mesh files. The format is chosen by extension (case-insensitive):
// .obj, .ply, .off, .gltf, .glb. Readers throw InputError naming the file, the line (text
// formats) or byte offset (binary formats) and the reason; they never return a partial mesh.
// Writers write a temporary file beside the target and rename it, so an existing file is
// never left half-written.
#pragma once

#include <filesystem>

#include "core/mesh.h"

namespace boneless {

// Reads any supported mesh file. N-gons are triangulated (fan, or ear clipping where a fan
// would fold). For glTF the first mesh's primitives are merged (see gltf_io.h for scenes).
Mesh read_mesh(const std::filesystem::path& path);

// Writes OBJ, PLY (binary little-endian) or glTF/GLB by extension. Normals and UVs are
// written when present. Throws InputError for an unsupported extension or an I/O failure.
void write_mesh(const Mesh& mesh, const std::filesystem::path& path);

}  // namespace boneless
