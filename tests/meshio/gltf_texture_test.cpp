// Embedded base-colour images: read_gltf keeps the encoded bytes of an image stored inside the
// file (GLB buffer view, data: URI) in Mesh::base_color_image, write_gltf embeds them again, and
// a damaged image reference is a clear InputError.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "meshio/gltf_io.h"
#include "support/run_command.h"

namespace boneless {
namespace {

namespace fs = std::filesystem;

std::vector<std::uint8_t> as_vector(std::string_view s) { return {s.begin(), s.end()}; }

std::string base64(std::string_view in) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < in.size(); i += 3) {
    std::uint32_t v = std::uint32_t(std::uint8_t(in[i])) << 16;
    if (i + 1 < in.size()) v |= std::uint32_t(std::uint8_t(in[i + 1])) << 8;
    if (i + 2 < in.size()) v |= std::uint32_t(std::uint8_t(in[i + 2]));
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < in.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += i + 2 < in.size() ? kAlphabet[v & 63] : '=';
  }
  return out;
}

// A one-triangle glTF with UVs and a textured material; `image` is the images[0] object and the
// buffer holds the geometry followed by `extra` (for buffer-view images).
std::string one_triangle_gltf(const nlohmann::json& image, const std::string& extra = "",
                              std::size_t image_view_length = 0) {
  std::string bin;
  auto put = [&](float f) { bin.append(reinterpret_cast<const char*>(&f), 4); };
  for (float f : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) put(f);
  for (float f : {0.f, 0.f, 1.f, 0.f, 0.f, 1.f}) put(f);
  bin += extra;
  nlohmann::json doc = {
      {"asset", {{"version", "2.0"}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", {{{"mesh", 0}}}},
      {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}, {"TEXCOORD_0", 1}}}, {"material", 0}}}}}}},
      {"materials", {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}}},
      {"textures", {{{"source", 0}}}},
      {"images", {image}},
      {"accessors",
       {{{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}, {"min", {0, 0, 0}}, {"max", {1, 1, 0}}},
        {{"bufferView", 1}, {"componentType", 5126}, {"count", 3}, {"type", "VEC2"}}}},
      {"bufferViews",
       {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 36}},
        {{"buffer", 0}, {"byteOffset", 36}, {"byteLength", 24}},
        {{"buffer", 0}, {"byteOffset", 60}, {"byteLength", image_view_length ? image_view_length : extra.size()}}}},
      {"buffers", {{{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + base64(bin)}}}}};
  return doc.dump();
}

const std::string kFakePng = std::string("\x89PNG\r\n\x1a\n", 8) + "not really pixels, but the reader never decodes";

TEST(GltfTexture, BufferViewImageBytesAreKept) {
  const GltfAsset a = parse_gltf(one_triangle_gltf({{"bufferView", 2}, {"mimeType", "image/png"}}, kFakePng),
                                 "tri.gltf", fs::temp_directory_path());
  EXPECT_EQ(a.mesh.base_color_texture, "embedded:0");
  EXPECT_EQ(a.mesh.base_color_image, as_vector(kFakePng));
}

TEST(GltfTexture, DataUriImageBytesAreKept) {
  const GltfAsset a = parse_gltf(one_triangle_gltf({{"uri", "data:image/png;base64," + base64(kFakePng)}}),
                                 "tri.gltf", fs::temp_directory_path());
  EXPECT_EQ(a.mesh.base_color_texture, "embedded:0");
  EXPECT_EQ(a.mesh.base_color_image, as_vector(kFakePng));
}

TEST(GltfTexture, ExternalImageKeepsOnlyItsPath) {
  const GltfAsset a = parse_gltf(one_triangle_gltf({{"uri", "no_such_dir/skin.png"}}), "tri.gltf",
                                 fs::temp_directory_path());
  EXPECT_EQ(a.mesh.base_color_texture, "no_such_dir/skin.png");
  EXPECT_TRUE(a.mesh.base_color_image.empty());
}

TEST(GltfTexture, ImageViewOutsideItsBufferIsAClearError) {
  try {
    parse_gltf(one_triangle_gltf({{"bufferView", 2}, {"mimeType", "image/png"}}, kFakePng, 4096), "tri.gltf",
               fs::temp_directory_path());
    ADD_FAILURE() << "an image view past the end of its buffer was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "tri.gltf");
    EXPECT_EQ(e.where(), "image 0");
    EXPECT_NE(e.reason().find("outside buffer"), std::string::npos) << e.what();
  }
}

TEST(GltfTexture, WriteEmbedsTheImageAndReadsItBack) {
  Mesh m;
  m.positions = {Vec3f::Zero(), Vec3f::UnitX(), Vec3f::UnitY()};
  m.triangles = {Tri{0, 1, 2}};
  m.uvs = {Vec2f::Zero(), Vec2f::UnitX(), Vec2f::UnitY()};
  m.base_color_texture = "embedded:3";
  const std::string jpeg = std::string("\xFF\xD8\xFF\xE0", 4) + "odd length payload" + "\xFF\xD9";
  m.base_color_image = as_vector(jpeg);
  const fs::path dir = fs::temp_directory_path() / ("boneless_gltf_texture_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (const char* name : {"out.glb", "out.gltf"}) {
    write_gltf(m, dir / name);
    const GltfAsset a = read_gltf(dir / name);
    EXPECT_EQ(a.mesh.base_color_texture, "embedded:0") << name;
    EXPECT_EQ(a.mesh.base_color_image, m.base_color_image) << name;
    EXPECT_EQ(a.mesh.uvs, m.uvs) << name;
    EXPECT_EQ(a.mesh.positions, m.positions) << name;
  }
  // Bytes that are neither PNG nor JPEG are refused, and the existing file stays as it was.
  const std::string before = test::read_text(dir / "out.glb");
  Mesh bad = m;
  bad.base_color_image = as_vector("GIF89a");
  EXPECT_THROW(write_gltf(bad, dir / "out.glb"), InputError);
  EXPECT_EQ(test::read_text(dir / "out.glb"), before);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace boneless
