// Base-colour textures: external files through stb_image, glTF-embedded images through tinygltf.
#include "runtime/texture.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <string>

#include "core/error.h"

namespace boneless::runtime {
namespace {

RgbaImage embedded_image(const std::filesystem::path& file, int index) {
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const bool ok = ext == ".glb" ? loader.LoadBinaryFromFile(&model, &err, &warn, file.string())
                                : loader.LoadASCIIFromFile(&model, &err, &warn, file.string());
  if (!ok) throw InputError(file.string(), "", "cannot read the embedded texture: " + err);
  if (index < 0 || index >= static_cast<int>(model.images.size()))
    throw InputError(file.string(), "image " + std::to_string(index), "no such embedded image");
  const tinygltf::Image& im = model.images[index];
  if (im.bits != 8 || im.component < 1 || im.component > 4 || im.width <= 0 || im.height <= 0 ||
      im.image.size() < std::size_t(im.width) * im.height * im.component)
    throw InputError(file.string(), "image " + std::to_string(index), "unsupported embedded image format");
  RgbaImage out;
  out.width = static_cast<std::uint32_t>(im.width);
  out.height = static_cast<std::uint32_t>(im.height);
  out.pixels.resize(std::size_t(im.width) * im.height * 4);
  for (std::size_t i = 0; i < std::size_t(im.width) * im.height; ++i) {
    const unsigned char* s = &im.image[i * im.component];
    std::uint8_t* d = &out.pixels[i * 4];
    d[0] = s[0];
    d[1] = im.component >= 3 ? s[1] : s[0];
    d[2] = im.component >= 3 ? s[2] : s[0];
    d[3] = im.component == 4 ? s[3] : (im.component == 2 ? s[1] : 255);
  }
  return out;
}

}  // namespace

RgbaImage load_base_color_texture(const Mesh& mesh, const std::filesystem::path& mesh_file) {
  if (!mesh.has_uvs() || mesh.base_color_texture.empty()) return {};
  const std::string& ref = mesh.base_color_texture;
  if (ref.rfind("embedded:", 0) == 0) {
    int index = -1;
    try {
      index = std::stoi(ref.substr(9));
    } catch (const std::exception&) {
      throw InputError(mesh_file.string(), "", "bad embedded texture reference '" + ref + "'");
    }
    return embedded_image(mesh_file, index);
  }
  return read_image(mesh_file.parent_path() / ref);
}

}  // namespace boneless::runtime
