// The base-colour texture of a mesh read by core/mesh_io.h, as the RGBA8 image
// Renderer::set_mesh takes.
#pragma once

#include <filesystem>

#include "core/mesh.h"
#include "runtime/image.h"

namespace boneless::runtime {

// Returns an empty image when the mesh has no UVs or names no texture. Otherwise reads
// mesh.base_color_texture: a path relative to `mesh_file`'s folder, or "embedded:<index>" for an
// image inside the glTF/GLB file itself. Throws InputError naming the file when the texture is
// named but cannot be read or decoded.
RgbaImage load_base_color_texture(const Mesh& mesh, const std::filesystem::path& mesh_file);

}  // namespace boneless::runtime
