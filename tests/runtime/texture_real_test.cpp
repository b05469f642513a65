// The real CesiumMan (label `real`): its embedded JPEG decodes to the size the JPEG's own frame
// header gives, and drawn with it the character's pixels change while its silhouette does not.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "meshio/gltf_io.h"
#include "runtime/camera.h"
#include "runtime/texture.h"
#include "support/test_data.h"
#include "vulkan_env.h"

namespace boneless::runtime {
namespace {

namespace fs = std::filesystem;

// Width and height from a JPEG's start-of-frame segment, read here independently of stb_image.
std::pair<std::uint32_t, std::uint32_t> jpeg_size(const std::vector<std::uint8_t>& j) {
  std::size_t p = 2;
  while (p + 9 < j.size()) {
    if (j[p] != 0xFF) return {0, 0};
    const std::uint8_t marker = j[p + 1];
    const std::size_t len = std::size_t(j[p + 2]) << 8 | j[p + 3];
    if (marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC)
      return {std::uint32_t(j[p + 7]) << 8 | j[p + 8], std::uint32_t(j[p + 5]) << 8 | j[p + 6]};
    p += 2 + len;
  }
  return {0, 0};
}

TEST(EmbeddedTextureReal, CesiumManTextureDecodesAndShowsInTheRender) {
  BONELESS_REQUIRE_DATA("gltf/CesiumMan.glb");
  const fs::path file = test::data_file("gltf/CesiumMan.glb");
  const GltfAsset a = read_gltf(file);
  const RgbaImage tex = load_base_color_texture(a.mesh, "/nonexistent/cm.rig");
  const auto [w, h] = jpeg_size(a.mesh.base_color_image);
  ASSERT_GT(w, 0u);
  EXPECT_EQ(tex.width, w);
  EXPECT_EQ(tex.height, h);
  EXPECT_EQ(tex.pixels.size(), std::size_t(w) * h * 4);

  RendererOptions o;
  o.ground = false;
  o.validation = true;
  o.shading.background = Vec3f::Zero();
  BONELESS_OFFSCREEN_OR_SKIP(r, 160, 240, o);
  // The bind pose, turned from the mesh's Z-up to the renderer's Y-up, seen from the front.
  std::vector<Vec3f> pos;
  for (const Vec3f& p : a.mesh.positions) pos.emplace_back(p.x(), p.z(), -p.y());
  const Camera cam = Camera::framing(bounding_box(pos), 0.3f, 0.1f);
  auto render = [&](bool textured) {
    r->set_mesh(a.mesh.vertex_count(), a.mesh.triangles,
                textured ? std::span<const Vec2f>(a.mesh.uvs) : std::span<const Vec2f>(), textured ? tex : RgbaImage{});
    r->draw(pos, {}, cam);
    return r->read_pixels();
  };
  const RgbaImage plain = render(false), textured = render(true);
  // The untextured material is grey; CesiumMan's texture has blue and green panels.
  auto coloured = [](const std::uint8_t* p) {
    return std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]}) > 40;
  };
  std::size_t covered = 0, differ = 0, silhouette_mismatch = 0, coloured_plain = 0, coloured_textured = 0;
  for (std::uint32_t y = 0; y < plain.height; ++y)
    for (std::uint32_t x = 0; x < plain.width; ++x) {
      const std::uint8_t* p = plain.at(x, y);
      const std::uint8_t* t = textured.at(x, y);
      const bool in_p = p[0] | p[1] | p[2], in_t = t[0] | t[1] | t[2];
      silhouette_mismatch += in_p != in_t;
      if (!in_p) continue;
      ++covered;
      differ += std::abs(int(p[0]) - t[0]) + std::abs(int(p[1]) - t[1]) + std::abs(int(p[2]) - t[2]) > 24;
      coloured_plain += coloured(p);
      coloured_textured += coloured(t);
    }
  ASSERT_GT(covered, 1000u) << "the character should fill part of the image";
  EXPECT_GT(differ, covered / 5) << "the texture should change many of the character's pixels";
  EXPECT_EQ(coloured_plain, 0u);
  EXPECT_GT(coloured_textured, covered / 20) << "the texture's colours should show";
  EXPECT_LT(silhouette_mismatch, covered / 50) << "the texture must not change the silhouette";
  EXPECT_EQ(r->validation_errors() + r->validation_warnings(), 0u);
}

}  // namespace
}  // namespace boneless::runtime
