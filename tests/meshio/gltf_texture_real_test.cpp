// Embedded base-colour images of the real glTF files (label `real`): the bytes read_gltf keeps
// are the file's own image bytes, found here independently of the reader.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "meshio/gltf_io.h"
#include "support/run_command.h"
#include "support/test_data.h"

namespace boneless {
namespace {

namespace fs = std::filesystem;

std::vector<std::uint8_t> as_vector(std::string_view s) { return {s.begin(), s.end()}; }

// The bytes of image `img`'s buffer view, found by reading the GLB container here (not through
// the reader under test).
std::string glb_image_bytes(const std::string& glb, int img) {
  std::uint32_t json_len;
  std::memcpy(&json_len, glb.data() + 12, 4);
  const nlohmann::json doc = nlohmann::json::parse(glb.substr(20, json_len));
  const nlohmann::json& view = doc["bufferViews"][doc["images"][img]["bufferView"].get<int>()];
  const std::size_t bin = 20 + json_len + 8;
  return glb.substr(bin + view.value("byteOffset", std::size_t(0)), view["byteLength"].get<std::size_t>());
}

TEST(GltfTextureReal, CesiumManKeepsItsEmbeddedJpeg) {
  BONELESS_REQUIRE_DATA("gltf/CesiumMan.glb");
  const fs::path file = test::data_file("gltf/CesiumMan.glb");
  const GltfAsset a = read_gltf(file);
  EXPECT_EQ(a.mesh.base_color_texture, "embedded:0");
  const std::string expected = glb_image_bytes(test::read_text(file), 0);
  ASSERT_FALSE(expected.empty());
  EXPECT_EQ(a.mesh.base_color_image, as_vector(expected));
  // A whole JPEG: start-of-image and end-of-image markers.
  ASSERT_GE(a.mesh.base_color_image.size(), 4u);
  EXPECT_EQ(a.mesh.base_color_image[0], 0xFF);
  EXPECT_EQ(a.mesh.base_color_image[1], 0xD8);
  EXPECT_EQ(a.mesh.base_color_image.end()[-2], 0xFF);
  EXPECT_EQ(a.mesh.base_color_image.end()[-1], 0xD9);
}

TEST(GltfTextureReal, FoxGlbEmbedsTheSameBytesAsItsSeparateTexture) {
  BONELESS_REQUIRE_DATA("gltf/Fox.glb");
  BONELESS_REQUIRE_DATA("gltf/Fox_separate/Texture.png");
  const GltfAsset glb = read_gltf(test::data_file("gltf/Fox.glb"));
  EXPECT_EQ(glb.mesh.base_color_image, as_vector(test::read_text(test::data_file("gltf/Fox_separate/Texture.png"))));
  const GltfAsset sep = read_gltf(test::data_file("gltf/Fox_separate/Fox.gltf"));
  EXPECT_EQ(sep.mesh.base_color_texture, "Texture.png");
  EXPECT_TRUE(sep.mesh.base_color_image.empty()) << "an external texture stays a path";
}

}  // namespace
}  // namespace boneless
