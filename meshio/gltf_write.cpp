// glTF 2.0 writer for a single Mesh: .gltf (JSON, buffer as base64 data URI) or .glb.
#include <nlohmann/json.hpp>

#include <bit>
#include <cstring>

#include "core/atomic_file.h"
#include "core/error.h"
#include "meshio/gltf_io.h"
#include "core/text_reader.h"

namespace boneless {

namespace {

std::string base64(std::string_view in) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const std::uint32_t v = std::uint32_t(std::uint8_t(in[i])) << 16 | std::uint32_t(std::uint8_t(in[i + 1])) << 8 |
                            std::uint32_t(std::uint8_t(in[i + 2]));
    out += kAlphabet[v >> 18];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i + 1 == in.size()) {
    const std::uint32_t v = std::uint32_t(std::uint8_t(in[i])) << 16;
    out += kAlphabet[v >> 18];
    out += kAlphabet[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == in.size()) {
    const std::uint32_t v = std::uint32_t(std::uint8_t(in[i])) << 16 | std::uint32_t(std::uint8_t(in[i + 1])) << 8;
    out += kAlphabet[v >> 18];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

template <class T>
void append_le(std::string& out, T value) {
  char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  if constexpr (std::endian::native == std::endian::big)
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
  out.append(raw, sizeof(T));
}

}  // namespace

void write_gltf(const Mesh& mesh, const std::filesystem::path& path) {
  const std::string file = path.string();
  validate_mesh(mesh, file);
  const std::string ext = detail::to_lower(path.extension().string());
  const bool glb = ext == ".glb";
  if (!glb && ext != ".gltf") throw InputError(file, "", "glTF output needs the extension .gltf or .glb");
  using nlohmann::json;
  std::string bin;
  json views = json::array(), accessors = json::array(), attributes = json::object();
  auto add_view = [&](std::size_t offset, std::size_t length, int target) {
    views.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", length}, {"target", target}});
    return int(views.size()) - 1;
  };
  const std::size_t n = mesh.positions.size();
  {  // POSITION with the bounds the spec requires
    const std::size_t at = bin.size();
    const BoundingBox box = bounding_box(mesh.positions);
    for (const Vec3f& p : mesh.positions)
      for (int k = 0; k < 3; ++k) append_le(bin, p[k]);
    json a = {{"bufferView", add_view(at, bin.size() - at, 34962)},
              {"componentType", 5126}, {"count", n}, {"type", "VEC3"}};
    if (n > 0) {
      a["min"] = {box.min.x(), box.min.y(), box.min.z()};
      a["max"] = {box.max.x(), box.max.y(), box.max.z()};
    }
    accessors.push_back(a);
    attributes["POSITION"] = int(accessors.size()) - 1;
  }
  if (mesh.has_normals()) {
    const std::size_t at = bin.size();
    for (const Vec3f& v : mesh.normals)
      for (int k = 0; k < 3; ++k) append_le(bin, v[k]);
    accessors.push_back({{"bufferView", add_view(at, bin.size() - at, 34962)},
                         {"componentType", 5126}, {"count", n}, {"type", "VEC3"}});
    attributes["NORMAL"] = int(accessors.size()) - 1;
  }
  if (mesh.has_uvs()) {
    const std::size_t at = bin.size();
    for (const Vec2f& v : mesh.uvs)
      for (int k = 0; k < 2; ++k) append_le(bin, v[k]);
    accessors.push_back({{"bufferView", add_view(at, bin.size() - at, 34962)},
                         {"componentType", 5126}, {"count", n}, {"type", "VEC2"}});
    attributes["TEXCOORD_0"] = int(accessors.size()) - 1;
  }
  const std::size_t idx_at = bin.size();
  for (const Tri& t : mesh.triangles)
    for (std::uint32_t i : t) append_le(bin, i);
  accessors.push_back({{"bufferView", add_view(idx_at, bin.size() - idx_at, 34963)},
                       {"componentType", 5125}, {"count", mesh.triangles.size() * 3}, {"type", "SCALAR"}});
  json primitive = {{"attributes", attributes}, {"indices", int(accessors.size()) - 1}, {"mode", 4}};
  json image;  // the base-colour image: embedded bytes (a buffer view after the indices) or a URI
  if (!mesh.base_color_image.empty()) {
    const std::vector<std::uint8_t>& im = mesh.base_color_image;
    const bool png = im.size() >= 8 && std::memcmp(im.data(), "\x89PNG\r\n\x1a\n", 8) == 0;
    const bool jpeg = im.size() >= 3 && im[0] == 0xFF && im[1] == 0xD8 && im[2] == 0xFF;
    if (!png && !jpeg) throw InputError(file, "embedded image", "base-colour image is neither PNG nor JPEG");
    const std::size_t at = bin.size();
    bin.append(reinterpret_cast<const char*>(im.data()), im.size());
    views.push_back({{"buffer", 0}, {"byteOffset", at}, {"byteLength", im.size()}});
    image = {{"bufferView", int(views.size()) - 1}, {"mimeType", png ? "image/png" : "image/jpeg"}};
  } else if (!mesh.base_color_texture.empty() && mesh.base_color_texture.rfind("embedded:", 0) != 0) {
    image = {{"uri", mesh.base_color_texture}};
  }
  json doc = {{"asset", {{"version", "2.0"}, {"generator", "boneless"}}},
              {"scene", 0},
              {"scenes", json::array({{{"nodes", {0}}}})},
              {"nodes", json::array({{{"mesh", 0}}})},
              {"bufferViews", views},
              {"accessors", accessors}};
  if (!image.is_null()) {
    doc["images"] = json::array({image});
    doc["textures"] = json::array({{{"source", 0}}});
    doc["materials"] = json::array({{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}});
    primitive["material"] = 0;
  }
  doc["meshes"] = json::array({{{"primitives", json::array({primitive})}}});
  if (glb) {
    while (bin.size() % 4) bin.push_back('\0');
    doc["buffers"] = json::array({{{"byteLength", bin.size()}}});
    std::string text = doc.dump();
    while (text.size() % 4) text.push_back(' ');
    std::string out;
    const std::size_t total = 12 + 8 + text.size() + (bin.empty() ? 0 : 8 + bin.size());
    if (total > 0xffffffffull) throw InputError(file, "", "mesh too large for a GLB file (over 4 GiB)");
    append_le(out, std::uint32_t(0x46546C67));
    append_le(out, std::uint32_t(2));
    append_le(out, std::uint32_t(total));
    append_le(out, std::uint32_t(text.size()));
    append_le(out, std::uint32_t(0x4E4F534A));
    out += text;
    if (!bin.empty()) {
      append_le(out, std::uint32_t(bin.size()));
      append_le(out, std::uint32_t(0x004E4942));
      out += bin;
    }
    write_file_atomically(path, out);
  } else {
    doc["buffers"] = json::array(
        {{{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + base64(bin)}}});
    write_file_atomically(path, doc.dump(1) + "\n");
  }
}

}  // namespace boneless
