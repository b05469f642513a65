// The base-colour texture of a mesh (read by meshio/mesh_io.h or loaded from a rig), as the RGBA8
// image Renderer::set_mesh takes.
#pragma once

#include <filesystem>

#include "core/mesh.h"
#include "runtime/image.h"

namespace boneless::runtime {

// Returns an empty image when the mesh has no UVs or names no texture. Otherwise:
// - mesh.base_color_image non-empty (an image embedded in the glTF/GLB, carried by the rig):
//   decodes those bytes from memory; the file is not re-opened.
// - mesh.base_color_texture a path: reads it relative to `mesh_file`'s folder.
// - "embedded:<n>" without bytes (a mesh whose image bytes were not kept): an error.
// `mesh_file` is the file the mesh came from (mesh or rig); it names errors. Throws
// InputError(mesh_file, "embedded image", reason) when embedded bytes do not decode, and
// InputError naming the texture file when an external texture cannot be read or decoded.
RgbaImage load_base_color_texture(const Mesh& mesh, const std::filesystem::path& mesh_file);

}  // namespace boneless::runtime
