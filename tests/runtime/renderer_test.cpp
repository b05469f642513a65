// Offscreen rendering against an independent CPU rasterisation of the same mesh and camera
// (silhouette IoU, Blinn-Phong shading), plus properties of the ground shadow, markers,
// wireframe, texture and compute-shader normals.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/mesh.h"
#include "assets/shapes.h"
#include "runtime/face_culling.h"
#include "runtime/renderer.h"
#include "vulkan_env.h"

namespace boneless::runtime {
namespace {

struct Reference {
  std::vector<bool> covered;
  std::vector<Vec3f> color;  // gamma-encoded 0..1
};

// Scan-converts the triangles with a z-buffer at pixel centres, interpolates world position
// and normal perspective-correctly and shades with the formula documented in renderer.h.
Reference rasterise(const Mesh& mesh, const Camera& cam, int w, int h, const Shading& s) {
  const Mat4f vp = cam.view_projection(static_cast<float>(w) / h);
  const std::vector<Vec3f> normals = vertex_normals(mesh.positions, mesh.triangles);
  std::vector<Eigen::Vector4f> clip;
  for (const Vec3f& p : mesh.positions) clip.push_back(vp * Eigen::Vector4f(p.x(), p.y(), p.z(), 1.0f));
  Reference ref;
  ref.covered.assign(w * h, false);
  ref.color.assign(w * h, Vec3f::Zero());
  std::vector<float> depth(w * h, std::numeric_limits<float>::infinity());
  const Vec3f eye = cam.eye();
  const Vec3f l = -s.light_dir.normalized();
  for (const Tri& t : mesh.triangles) {
    Eigen::Vector2f px[3];
    float z[3], inv_w[3];
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector4f& c = clip[t[k]];
      EXPECT_GT(c.w(), 0.0f);
      inv_w[k] = 1.0f / c.w();
      px[k] = {(c.x() * inv_w[k] * 0.5f + 0.5f) * w, (c.y() * inv_w[k] * 0.5f + 0.5f) * h};
      z[k] = c.z() * inv_w[k];
    }
    const float area = (px[1] - px[0]).x() * (px[2] - px[0]).y() - (px[1] - px[0]).y() * (px[2] - px[0]).x();
    if (std::abs(area) < 1e-12f) continue;
    const int x0 = std::max(0, (int)std::floor(std::min({px[0].x(), px[1].x(), px[2].x()})));
    const int x1 = std::min(w - 1, (int)std::ceil(std::max({px[0].x(), px[1].x(), px[2].x()})));
    const int y0 = std::max(0, (int)std::floor(std::min({px[0].y(), px[1].y(), px[2].y()})));
    const int y1 = std::min(h - 1, (int)std::ceil(std::max({px[0].y(), px[1].y(), px[2].y()})));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const Eigen::Vector2f p(x + 0.5f, y + 0.5f);
        float b[3];
        for (int k = 0; k < 3; ++k) {
          const Eigen::Vector2f& a = px[(k + 1) % 3];
          const Eigen::Vector2f& c = px[(k + 2) % 3];
          b[k] = ((c - a).x() * (p - a).y() - (c - a).y() * (p - a).x()) / area;
        }
        if (b[0] < 0 || b[1] < 0 || b[2] < 0) continue;
        const float zz = b[0] * z[0] + b[1] * z[1] + b[2] * z[2];
        if (zz >= depth[y * w + x]) continue;
        depth[y * w + x] = zz;
        float pw[3], sum = 0;
        for (int k = 0; k < 3; ++k) sum += pw[k] = b[k] * inv_w[k];
        Vec3f world = Vec3f::Zero(), n = Vec3f::Zero();
        for (int k = 0; k < 3; ++k) {
          world += pw[k] / sum * mesh.positions[t[k]];
          n += pw[k] / sum * normals[t[k]];
        }
        n.normalize();
        const Vec3f v = (eye - world).normalized();
        if (n.dot(v) < 0) n = -n;
        const Vec3f hv = (l + v).normalized();
        const float diff = std::max(n.dot(l), 0.0f);
        const float spec = diff > 0 ? std::pow(std::max(n.dot(hv), 0.0f), s.shininess) : 0.0f;
        Vec3f c = s.base_color * (s.ambient + s.diffuse * diff) + Vec3f::Constant(s.specular * spec);
        for (int k = 0; k < 3; ++k) c[k] = std::pow(std::clamp(c[k], 0.0f, 1.0f), 1.0f / 2.2f);
        ref.covered[y * w + x] = true;
        ref.color[y * w + x] = c;
      }
  }
  return ref;
}

RendererOptions bare_options() {
  RendererOptions o;
  o.ground = false;
  o.shading.background = Vec3f::Zero();
  o.validation = true;
  return o;
}

Mesh test_mesh() {
  Mesh m = make_icosphere(3, 1.0f);
  for (Vec3f& p : m.positions) p = Vec3f(1.3f * p.x(), 0.8f * p.y() + 0.1f * p.x() * p.x(), p.z()) + Vec3f(0.2f, 1.0f, -0.3f);
  return m;
}

bool is_background(const RgbaImage& im, int x, int y) {
  const std::uint8_t* p = im.at(x, y);
  return p[0] == 0 && p[1] == 0 && p[2] == 0;
}

TEST(Renderer, OffscreenMatchesCpuRasterisation) {
  const int w = 320, h = 240;
  RendererOptions o = bare_options();
  BONELESS_OFFSCREEN_OR_SKIP(r, w, h, o);
  const Mesh mesh = test_mesh();
  r->set_mesh(mesh.vertex_count(), mesh.triangles, {}, {});
  const Camera cam = Camera::framing(bounding_box(mesh.positions), 0.6f, 0.35f);
  r->draw(mesh.positions, {}, cam);
  const RgbaImage im = r->read_pixels();
  ASSERT_EQ(im.width, (std::uint32_t)w);
  ASSERT_EQ(im.height, (std::uint32_t)h);

  const Reference ref = rasterise(mesh, cam, w, h, o.shading);
  std::size_t both = 0, either = 0, ref_count = 0, close = 0;
  double abs_sum = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool gpu = !is_background(im, x, y), cpu = ref.covered[y * w + x];
      ref_count += cpu;
      both += gpu && cpu;
      either += gpu || cpu;
      if (gpu && cpu) {
        float worst = 0;
        for (int k = 0; k < 3; ++k) {
          const float d = std::abs(im.at(x, y)[k] / 255.0f - ref.color[y * w + x][k]);
          abs_sum += d;
          worst = std::max(worst, d);
        }
        close += worst <= 6.0f / 255.0f;
      }
    }
  ASSERT_GT(ref_count, std::size_t(w * h / 10)) << "the mesh should fill a good part of the frame";
  const double iou = double(both) / double(either);
  std::printf("silhouette IoU %.4f, mean |diff| %.3f/255, within 6/255: %.4f\n", iou,
              255.0 * abs_sum / (3.0 * both), double(close) / both);
  EXPECT_GE(iou, 0.99);
  const double mean_abs = abs_sum / (3.0 * both);
  EXPECT_LE(mean_abs, 1.5 / 255.0);
  EXPECT_GE(double(close) / both, 0.99);
  EXPECT_EQ(r->validation_errors(), 0u);
  EXPECT_EQ(r->validation_warnings(), 0u);
}


double luminance(const RgbaImage& im, int x, int y) {
  const std::uint8_t* p = im.at(x, y);
  return 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
}

// Pixel of a world point for the renderer's camera.
Eigen::Vector2i project(const Camera& cam, const Vec3f& p, int w, int h) {
  const Eigen::Vector4f c = cam.view_projection(float(w) / h) * Eigen::Vector4f(p.x(), p.y(), p.z(), 1.0f);
  return {int((c.x() / c.w() * 0.5f + 0.5f) * w), int((c.y() / c.w() * 0.5f + 0.5f) * h)};
}

TEST(Renderer, HundredFramesCleanUnderValidationAndSyncValidation) {
  RendererOptions o;
  o.validation = true;
  o.synchronization_validation = true;
  o.wireframe = true;
  BONELESS_OFFSCREEN_OR_SKIP(r, 256, 192, o);
  Mesh mesh = make_capsule(0.3f, 1.5f, 24, 12, 6);
  r->set_mesh(mesh.vertex_count(), mesh.triangles, {}, {});
  const Camera cam = Camera::framing(bounding_box(mesh.positions));
  std::vector<Vec3f> pos = mesh.positions;
  for (int f = 0; f < 100; ++f) {
    for (std::size_t i = 0; i < pos.size(); ++i)
      pos[i] = mesh.positions[i] + Vec3f(0.2f * std::sin(0.1f * f + mesh.positions[i].y()), 0, 0);
    std::vector<Vec3f> markers = {pos[0], pos[pos.size() / 2]};
    r->options().normals = f % 2 ? NormalsMode::kCompute : NormalsMode::kCpu;
    r->set_overlay_text("frame " + std::to_string(f));
    const FrameTimings t = r->draw(pos, markers, cam);
    EXPECT_TRUE(t.presented);
    if (f == 50) r->resize(200, 150);
  }
  EXPECT_FALSE(r->read_pixels().empty());
  EXPECT_EQ(r->read_pixels().width, 200u);
  EXPECT_EQ(r->validation_errors(), 0u);
  EXPECT_EQ(r->validation_warnings(), 0u);
}

TEST(Renderer, ComputeNormalsMatchCpuNormals) {
  BONELESS_OFFSCREEN_OR_SKIP(r, 256, 192, bare_options());
  const Mesh mesh = test_mesh();
  r->set_mesh(mesh.vertex_count(), mesh.triangles, {}, {});
  const Camera cam = Camera::framing(bounding_box(mesh.positions), 0.3f, 0.2f);
  r->draw(mesh.positions, {}, cam);
  const RgbaImage cpu = r->read_pixels();
  r->options().normals = NormalsMode::kCompute;
  r->draw(mesh.positions, {}, cam);
  const RgbaImage gpu = r->read_pixels();
  ASSERT_EQ(cpu.pixels.size(), gpu.pixels.size());
  int worst = 0;
  std::size_t lit = 0;
  for (std::size_t i = 0; i < cpu.pixels.size(); ++i) {
    worst = std::max(worst, std::abs(int(cpu.pixels[i]) - int(gpu.pixels[i])));
    lit += cpu.pixels[i] > 0;
  }
  EXPECT_GT(lit, cpu.pixels.size() / 10);
  EXPECT_LE(worst, 2);
  EXPECT_EQ(r->validation_errors() + r->validation_warnings(), 0u);
}

TEST(Renderer, ContactShadowDarkensGroundUnderTheMeshOnly) {
  RendererOptions o;
  o.validation = true;
  BONELESS_OFFSCREEN_OR_SKIP(r, 320, 240, o);
  Mesh mesh = make_icosphere(3, 0.5f);
  for (Vec3f& p : mesh.positions) p.y() += 0.5f;  // resting on y = 0
  r->set_mesh(mesh.vertex_count(), mesh.triangles, {}, {});
  r->set_ground_height(0.0f);
  Camera cam = Camera::framing(bounding_box(mesh.positions), 0.0f, 0.9f);
  r->draw(mesh.positions, {}, cam);
  const RgbaImage with = r->read_pixels();
  r->options().shading.shadow_strength = 0;
  r->draw(mesh.positions, {}, cam);
  const RgbaImage without = r->read_pixels();
  // Just beside the contact point (in front of the sphere, towards the camera) and far away.
  const Eigen::Vector2i near_px = project(cam, Vec3f(0, 0, 0.45f), 320, 240);
  const Eigen::Vector2i far_px = project(cam, Vec3f(0.9f, 0, 0.4f), 320, 240);
  ASSERT_TRUE(near_px.x() >= 0 && near_px.x() < 320 && near_px.y() >= 0 && near_px.y() < 240);
  ASSERT_TRUE(far_px.x() >= 0 && far_px.x() < 320 && far_px.y() >= 0 && far_px.y() < 240);
  EXPECT_LT(luminance(with, near_px.x(), near_px.y()), 0.93 * luminance(without, near_px.x(), near_px.y()));
  EXPECT_NEAR(luminance(with, far_px.x(), far_px.y()), luminance(without, far_px.x(), far_px.y()), 1.0);
  EXPECT_EQ(r->validation_errors() + r->validation_warnings(), 0u);
}

TEST(Renderer, MarkersAndWireframeAppearWhereExpected) {
  RendererOptions o = bare_options();
  BONELESS_OFFSCREEN_OR_SKIP(r, 320, 240, o);
  const Mesh mesh = test_mesh();
  r->set_mesh(mesh.vertex_count(), mesh.triangles, {}, {});
  const Camera cam = Camera::framing(bounding_box(mesh.positions), 0.6f, 0.35f);
  const Vec3f marker = cam.target + 0.4f * (cam.eye() - cam.target);  // in front of the mesh
  r->draw(mesh.positions, std::vector<Vec3f>{marker}, cam);
  const RgbaImage im = r->read_pixels();
  const Eigen::Vector2i m = project(cam, marker, 320, 240);
  const std::uint8_t* p = im.at(m.x(), m.y());
  EXPECT_GT(p[0], p[1]);
  EXPECT_GT(p[1], p[2] + 40) << "marker discs are orange";
  r->options().markers = false;
  r->draw(mesh.positions, std::vector<Vec3f>{marker}, cam);
  const RgbaImage plain = r->read_pixels();
  EXPECT_NE(plain.at(m.x(), m.y())[2], p[2]);

  if (!r->wireframe_supported()) GTEST_SKIP() << "device lacks fillModeNonSolid";
  r->options().wireframe = true;
  r->draw(mesh.positions, {}, cam);
  const RgbaImage wire = r->read_pixels();
  std::size_t darker = 0, inside = 0;
  for (std::uint32_t y = 0; y < 240; ++y)
    for (std::uint32_t x = 0; x < 320; ++x)
      if (!is_background(plain, x, y)) {
        ++inside;
        darker += luminance(wire, x, y) + 20 < luminance(plain, x, y);
      }
  EXPECT_GT(darker, inside / 20) << "wire lines cover part of the surface";
  EXPECT_LT(darker, inside) << "but not all of it";
  EXPECT_EQ(r->validation_errors() + r->validation_warnings(), 0u);
}

TEST(Renderer, BaseColourTextureFollowsUvs) {
  RendererOptions o = bare_options();
  o.shading.specular = 0;
  BONELESS_OFFSCREEN_OR_SKIP(r, 200, 200, o);
  // A square facing +z, u across x: left half of the texture red, right half green.
  Mesh quad;
  quad.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  quad.uvs = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
  quad.triangles = {Tri{0, 1, 2}, Tri{0, 2, 3}};
  RgbaImage tex;
  tex.width = 8;
  tex.height = 2;
  for (std::uint32_t y = 0; y < 2; ++y)
    for (std::uint32_t x = 0; x < 8; ++x) {
      const bool left = x < 4;
      tex.pixels.insert(tex.pixels.end(), {std::uint8_t(left ? 255 : 0), std::uint8_t(left ? 0 : 255), 0, 255});
    }
  r->set_mesh(4, quad.triangles, quad.uvs, tex);
  Camera cam = Camera::framing(bounding_box(quad.positions), 0.0f, 0.0f);
  r->draw(quad.positions, {}, cam);
  const RgbaImage im = r->read_pixels();
  const Eigen::Vector2i left = project(cam, Vec3f(-0.6f, 0, 0), 200, 200);
  const Eigen::Vector2i right = project(cam, Vec3f(0.6f, 0, 0), 200, 200);
  EXPECT_GT(im.at(left.x(), left.y())[0], 100);
  EXPECT_LT(im.at(left.x(), left.y())[1], 30);
  EXPECT_GT(im.at(right.x(), right.y())[1], 100);
  EXPECT_LT(im.at(right.x(), right.y())[0], 30);
  EXPECT_EQ(r->validation_errors() + r->validation_warnings(), 0u);
}

TEST(Renderer, ReadbackOnlyWhenAsked) {
  RendererOptions o = bare_options();
  o.readback = false;
  BONELESS_OFFSCREEN_OR_SKIP(r, 64, 48, o);
  const Mesh mesh = test_mesh();
  r->set_mesh(mesh.vertex_count(), mesh.triangles, {}, {});
  const Camera cam = Camera::framing(bounding_box(mesh.positions));
  r->draw(mesh.positions, {}, cam);
  EXPECT_TRUE(r->read_pixels().empty());
  r->capture_next_frame();
  r->draw(mesh.positions, {}, cam);
  const RgbaImage im = r->read_pixels();
  ASSERT_EQ(im.width, 64u);
  EXPECT_FALSE(is_background(im, 32, 24));
  r->draw(mesh.positions, {}, cam);
  EXPECT_TRUE(r->read_pixels().empty()) << "one capture per request";
  EXPECT_EQ(r->validation_errors() + r->validation_warnings(), 0u);
}

// The mesh with every other triangle moved onto copies of its vertices (same positions).
Mesh split_every_other_triangle(const Mesh& mesh) {
  Mesh m = mesh;
  const auto n = static_cast<std::uint32_t>(mesh.vertex_count());
  m.positions.insert(m.positions.end(), mesh.positions.begin(), mesh.positions.end());
  for (std::size_t f = 0; f < m.triangles.size(); f += 2)
    for (std::uint32_t& v : m.triangles[f]) v += n;
  return m;
}

// Back-face culling (face_culling.h): only a closed, consistently oriented surface qualifies.
TEST(FaceCulling, ClosedAndOrientedOnlyForWatertightConsistentMeshes) {
  const Mesh sphere = test_mesh();
  EXPECT_TRUE(closed_and_oriented(sphere.triangles));
  EXPECT_GT(signed_volume6(sphere.positions, sphere.triangles), 0.0);
  std::vector<Tri> reversed = sphere.triangles;
  for (Tri& t : reversed) std::swap(t[1], t[2]);
  EXPECT_TRUE(closed_and_oriented(reversed));
  EXPECT_LT(signed_volume6(sphere.positions, reversed), 0.0);
  // Volume of the unit-cube-like sphere does not depend on where it is.
  std::vector<Vec3f> moved = sphere.positions;
  for (Vec3f& p : moved) p += Vec3f(1000.0f, -500.0f, 250.0f);
  EXPECT_NEAR(signed_volume6(moved, sphere.triangles) / signed_volume6(sphere.positions, sphere.triangles), 1.0, 1e-3);

  std::vector<Tri> open(sphere.triangles.begin() + 1, sphere.triangles.end());  // one hole
  EXPECT_FALSE(closed_and_oriented(open));
  std::vector<Tri> one_flipped = sphere.triangles;
  std::swap(one_flipped[7][1], one_flipped[7][2]);
  EXPECT_FALSE(closed_and_oriented(one_flipped));
  std::vector<Tri> doubled = sphere.triangles;
  doubled.push_back(sphere.triangles[3]);
  EXPECT_FALSE(closed_and_oriented(doubled));
  EXPECT_FALSE(closed_and_oriented({}));
  EXPECT_FALSE(closed_and_oriented(std::vector<Tri>{{0, 0, 1}}));

  // Split at seams (as a file with UVs): every other triangle uses copies of its vertices.
  const Mesh split = split_every_other_triangle(sphere);
  EXPECT_FALSE(closed_and_oriented(split.triangles));
  EXPECT_TRUE(closed_and_oriented(split.triangles, split.positions));
  std::vector<Vec3f> moved_copy = split.positions;
  moved_copy.back() += Vec3f(0.0f, 1e-3f, 0.0f);  // a copy no longer where its original is: a crack
  EXPECT_FALSE(closed_and_oriented(split.triangles, moved_copy));
  EXPECT_FALSE(closed_and_oriented(open, sphere.positions));
}

std::size_t pixels_differing(const RgbaImage& a, const RgbaImage& b, int tolerance) {
  EXPECT_EQ(a.pixels.size(), b.pixels.size());
  std::size_t n = 0;
  for (std::size_t i = 0; i + 3 < std::min(a.pixels.size(), b.pixels.size()); i += 4)
    for (int k = 0; k < 3; ++k)
      if (std::abs(int(a.pixels[i + k]) - int(b.pixels[i + k])) > tolerance) {
        ++n;
        break;
      }
  return n;
}

// Culling the back faces of a closed mesh seen from outside changes no pixel (ground, shadow and
// markers included), whichever way its triangles wind; an open mesh and a camera inside the
// mesh's box are drawn without culling.
TEST(Renderer, BackFacesCulledOnlyWhereTheImageStaysTheSame) {
  RendererOptions o;
  o.validation = true;
  BONELESS_OFFSCREEN_OR_SKIP(r, 320, 240, o);
  const Mesh mesh = test_mesh();
  const Camera cam = Camera::framing(bounding_box(mesh.positions), 0.6f, 0.35f);
  std::vector<Tri> reversed = mesh.triangles;
  for (Tri& t : reversed) std::swap(t[1], t[2]);
  const std::vector<Vec3f> marker = {mesh.positions[0]};
  const std::vector<Tri>* variants[2] = {&mesh.triangles, &reversed};
  for (const std::vector<Tri>* tris : variants) {
    r->set_mesh(mesh.vertex_count(), *tris, {}, {});
    r->options().cull_closed = false;
    EXPECT_FALSE(r->draw(mesh.positions, marker, cam).culled);
    const RgbaImage all = r->read_pixels();
    r->options().cull_closed = true;
    EXPECT_TRUE(r->draw(mesh.positions, marker, cam).culled);
    const RgbaImage culled = r->read_pixels();
    std::size_t lit = 0;
    for (std::size_t i = 0; i < all.pixels.size(); i += 4) lit += all.pixels[i] != culled.pixels[0];
    EXPECT_GT(lit, all.pixels.size() / 40);
    EXPECT_LE(pixels_differing(all, culled, 1), all.pixels.size() / 4 / 2000) << (tris == &reversed ? "inside out" : "outward");
  }

  // Split at seams: culled all the same, with the same image.
  const Mesh split = split_every_other_triangle(mesh);
  r->set_mesh(split.vertex_count(), split.triangles, {}, {});
  r->options().cull_closed = false;
  r->draw(split.positions, {}, cam);
  const RgbaImage split_all = r->read_pixels();
  r->options().cull_closed = true;
  EXPECT_TRUE(r->draw(split.positions, {}, cam).culled);
  EXPECT_LE(pixels_differing(split_all, r->read_pixels(), 1), split_all.pixels.size() / 4 / 2000);

  std::vector<Tri> open;
  for (const Tri& t : mesh.triangles)
    if (mesh.positions[t[0]].z() < 0.2f) open.push_back(t);  // a bowl: its inside shows through the rim
  r->set_mesh(mesh.vertex_count(), open, {}, {});
  EXPECT_FALSE(r->draw(mesh.positions, {}, cam).culled);

  r->set_mesh(mesh.vertex_count(), mesh.triangles, {}, {});
  Camera inside = cam;
  inside.distance = 0.05f;
  inside.near_plane = 0.01f;
  EXPECT_FALSE(r->draw(mesh.positions, {}, inside).culled);
  EXPECT_EQ(r->validation_errors(), 0u);
  EXPECT_EQ(r->validation_warnings(), 0u);
}

TEST(Renderer, RejectsBadInput) {
  BONELESS_OFFSCREEN_OR_SKIP(r, 64, 64, bare_options());
  const Mesh mesh = make_icosphere(1);
  EXPECT_THROW(r->draw(mesh.positions, {}, Camera{}), std::logic_error);  // no mesh yet
  std::vector<Tri> bad = mesh.triangles;
  bad[0][1] = static_cast<std::uint32_t>(mesh.vertex_count());
  EXPECT_THROW(r->set_mesh(mesh.vertex_count(), bad, {}, {}), std::invalid_argument);
  r->set_mesh(mesh.vertex_count(), mesh.triangles, {}, {});
  std::vector<Vec3f> fewer(mesh.positions.begin(), mesh.positions.end() - 1);
  EXPECT_THROW(r->draw(fewer, {}, Camera{}), std::invalid_argument);
  EXPECT_THROW(Renderer::create(RenderTarget::kOffscreen, 0, 10), std::invalid_argument);
}

}  // namespace
}  // namespace boneless::runtime
