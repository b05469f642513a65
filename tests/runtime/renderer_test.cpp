// Offscreen rendering against an independent CPU rasterisation of the same mesh and camera
// (silhouette IoU, Blinn-Phong shading), plus properties of the ground shadow, markers,
// wireframe, texture and compute-shader normals.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/mesh.h"
#include "core/shapes.h"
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

}  // namespace
}  // namespace boneless::runtime
