// The overlay picture of contour fitting (issue 21, `--png`): the fitted mesh's silhouette under
// the traced contours (dissertation chapter 8, Figures 8.2 and 8.4 show the same comparison).
#include "offline/contours/overlay.h"

#include <algorithm>
#include <cmath>

#include "core/halfedge.h"
#include "offline/contours/silhouette.h"

namespace boneless::contours {

preview::RgbImage render_overlay(std::span<const Vec3d> positions, std::span<const Tri> triangles,
                                 const ContourSet& contours, std::span<const FeaturePair> features) {
  const Camera& cam = contours.camera;
  preview::RgbImage image;
  image.width = cam.width;
  image.height = cam.height;
  image.rgb.assign(std::size_t(cam.width) * std::size_t(cam.height) * 3, 255);
  const DepthBuffer depth = render_depth(positions, triangles, cam);
  for (std::size_t i = 0; i < depth.triangle.size(); ++i) {
    const std::uint32_t f = depth.triangle[i];
    if (f == kInvalidIndex) continue;
    const Tri& t = triangles[f];
    const Vec3d n = (positions[t[1]] - positions[t[0]]).cross(positions[t[2]] - positions[t[0]]).normalized();
    const Vec3d c = (positions[t[0]] + positions[t[1]] + positions[t[2]]) / 3.0;
    const double shade = std::abs(n.dot((cam.eye - c).normalized()));
    const auto g = std::uint8_t(std::clamp(110.0 + 120.0 * shade, 0.0, 255.0));
    image.rgb[3 * i] = image.rgb[3 * i + 1] = image.rgb[3 * i + 2] = g;
  }
  const HalfedgeMesh mesh(positions.size(), triangles);
  const Silhouette s = extract_silhouette(positions, triangles, mesh, cam);
  for (const auto& e : s.edges) {
    const Vec2d a = cam.project(positions[e[0]]), b = cam.project(positions[e[1]]);
    preview::draw_line(image, float(a.x()), float(a.y()), float(b.x()), float(b.y()), {30, 80, 230}, 2);
  }
  for (const Contour& c : contours.contours) {
    const std::size_t m = c.points.size();
    for (std::size_t k = 0; k + 1 < m + (c.closed ? 1 : 0); ++k) {
      const Vec2d& a = c.points[k];
      const Vec2d& b = c.points[(k + 1) % m];
      preview::draw_line(image, float(a.x()), float(a.y()), float(b.x()), float(b.y()), {220, 30, 30}, 1);
    }
  }
  for (const FeaturePair& f : features) {
    const float x = float(f.pixel.x()), y = float(f.pixel.y());
    preview::draw_line(image, x - 3, y, x + 3, y, {20, 170, 40}, 3);
  }
  return image;
}

void write_overlay_png(std::span<const Vec3d> positions, std::span<const Tri> triangles, const ContourSet& contours,
                       std::span<const FeaturePair> features, const std::filesystem::path& path) {
  preview::write_png(render_overlay(positions, triangles, contours, features), path);
}

}  // namespace boneless::contours
