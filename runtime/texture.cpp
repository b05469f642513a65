// Base-colour textures: images embedded in the glTF/GLB (their encoded bytes travel in the Mesh
// and the rig) decoded from memory, external files through stb_image (runtime/image.h).
#include "runtime/texture.h"

#include <string>

#include "core/error.h"

namespace boneless::runtime {

RgbaImage load_base_color_texture(const Mesh& mesh, const std::filesystem::path& mesh_file) {
  if (!mesh.has_uvs() || (mesh.base_color_texture.empty() && mesh.base_color_image.empty())) return {};
  if (!mesh.base_color_image.empty()) {
    try {
      return decode_image(mesh.base_color_image.data(), mesh.base_color_image.size(), mesh_file.string());
    } catch (const InputError& e) {
      throw InputError(mesh_file.string(), "embedded image",
                       e.reason() + " (" + std::to_string(mesh.base_color_image.size()) + " bytes)");
    }
  }
  const std::string& ref = mesh.base_color_texture;
  if (ref.rfind("embedded:", 0) == 0)
    throw InputError(mesh_file.string(), "embedded image",
                     "the mesh names texture '" + ref +
                         "' inside its source file but carries no image bytes (a rig baked before rig "
                         "version 2: re-bake it)");
  return read_image(mesh_file.parent_path() / ref);
}

}  // namespace boneless::runtime
