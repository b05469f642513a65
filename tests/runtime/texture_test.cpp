// Base-colour textures carried as encoded bytes in the Mesh (embedded in a GLB, kept by the rig):
// decoded from memory without opening any file, with clear errors for bad bytes.
#include "runtime/texture.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"

namespace boneless::runtime {
namespace {

namespace fs = std::filesystem;

std::vector<std::uint8_t> file_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

Mesh textured_triangle() {
  Mesh m;
  m.positions = {Vec3f::Zero(), Vec3f::UnitX(), Vec3f::UnitY()};
  m.triangles = {Tri{0, 1, 2}};
  m.uvs = {Vec2f::Zero(), Vec2f::UnitX(), Vec2f::UnitY()};
  m.base_color_texture = "embedded:0";
  return m;
}

// PNG bytes of a 3x2 image with distinct pixels (encoded by write_png, read back as a file).
std::pair<RgbaImage, std::vector<std::uint8_t>> small_png() {
  RgbaImage im;
  im.width = 3;
  im.height = 2;
  for (std::uint8_t i = 0; i < 6; ++i) im.pixels.insert(im.pixels.end(), {std::uint8_t(40 * i), std::uint8_t(255 - 30 * i), 7, 255});
  const fs::path p = fs::temp_directory_path() / ("boneless_texture_test_" + std::to_string(::getpid()) + ".png");
  write_png(im, p);
  std::vector<std::uint8_t> bytes = file_bytes(p);
  fs::remove(p);
  return {im, bytes};
}

TEST(EmbeddedTexture, DecodesTheMeshBytesWithoutOpeningAFile) {
  const auto [im, png] = small_png();
  Mesh m = textured_triangle();
  m.base_color_image = png;
  const RgbaImage got = load_base_color_texture(m, "/nonexistent/folder/character.rig");
  EXPECT_EQ(got.width, im.width);
  EXPECT_EQ(got.height, im.height);
  EXPECT_EQ(got.pixels, im.pixels);
  m.uvs.clear();
  EXPECT_TRUE(load_base_color_texture(m, "/nonexistent/folder/character.rig").empty()) << "no UVs: no texture";
}

TEST(EmbeddedTexture, BadBytesAreAnErrorNamingTheFileAndTheEmbeddedImage) {
  const auto [im, png] = small_png();
  for (std::size_t keep : {std::size_t(0), std::size_t(8), png.size() / 2}) {
    Mesh m = textured_triangle();
    m.base_color_image.assign(png.begin(), png.begin() + std::ptrdiff_t(keep));
    if (keep == 0) m.base_color_image = {'G', 'I', 'F', '?', 1, 2, 3};
    try {
      load_base_color_texture(m, "cm.rig");
      ADD_FAILURE() << "accepted " << m.base_color_image.size() << " bad bytes";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "cm.rig");
      EXPECT_EQ(e.where(), "embedded image");
      EXPECT_FALSE(e.reason().empty());
    }
  }
}

TEST(EmbeddedTexture, ReferenceWithoutBytesAsksForARebake) {
  try {
    load_base_color_texture(textured_triangle(), "old.rig");
    ADD_FAILURE() << "an embedded reference without bytes was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "old.rig");
    EXPECT_NE(e.reason().find("re-bake"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace boneless::runtime
