// The benchmark of issue 21 built from poses with the template's connectivity (Sumner & Popovic's
// cat and lion poses): contours of the pose (dissertation chapter 8 traces them over an image),
// the reference pose fitted to them, and the fit scored against the pose.
#include "offline/contours/pose_case.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/halfedge.h"
#include "offline/contours/silhouette.h"

namespace boneless::contours {

Camera pose_camera(std::span<const Vec3d> pose, double azimuth_deg, const PoseCaseOptions& options) {
  BoundingBox box;
  for (const Vec3d& p : pose) box.extend(p.cast<float>());
  constexpr double kPi = 3.14159265358979323846;
  Camera c;
  c.width = c.height = options.image_size;
  c.fov_y_deg = options.fov_y_deg;
  c.target = box.center().cast<double>();
  const double distance = options.margin * double(box.diagonal()) / (2.0 * std::tan(0.5 * options.fov_y_deg * kPi / 180.0));
  const double a = azimuth_deg * kPi / 180.0;
  c.eye = c.target + distance * Vec3d(std::cos(a), 0.0, std::sin(a));
  c.up = Vec3d::UnitY();
  c.finish();
  return c;
}

std::vector<FeaturePair> pick_features(std::span<const Vec3d> template_rest, std::span<const Vec3d> pose,
                                       std::span<const Tri> triangles, const Camera& camera, std::size_t count) {
  std::vector<FeaturePair> out;
  if (template_rest.empty() || count == 0) return out;
  const DepthBuffer depth = render_depth(pose, triangles, camera);
  const double tolerance = 1.5 * mean_edge_length(pose, triangles);
  auto visible = [&](std::uint32_t v) {
    const Vec2d px = camera.project(pose[v]);
    if (!(camera.depth(pose[v]) > 0) || !camera.inside(px)) return false;
    const int x = std::clamp(int(px.x()), 0, depth.width - 1), y = std::clamp(int(px.y()), 0, depth.height - 1);
    return camera.depth(pose[v]) <= double(depth.at(x, y)) + tolerance;
  };
  // Farthest-point sampling from the vertex farthest from the centroid.
  Vec3d centroid = Vec3d::Zero();
  for (const Vec3d& p : template_rest) centroid += p;
  centroid /= double(template_rest.size());
  std::uint32_t current = 0;
  double far = -1.0;
  for (std::uint32_t i = 0; i < template_rest.size(); ++i)
    if ((template_rest[i] - centroid).norm() > far) {
      far = (template_rest[i] - centroid).norm();
      current = i;
    }
  std::vector<double> nearest(template_rest.size(), std::numeric_limits<double>::infinity());
  for (std::size_t tries = 0; out.size() < count && tries < 20 * count; ++tries) {
    if (visible(current)) out.push_back({current, camera.project(pose[current])});
    for (std::uint32_t i = 0; i < template_rest.size(); ++i)
      nearest[i] = std::min(nearest[i], (template_rest[i] - template_rest[current]).norm());
    current = std::uint32_t(std::max_element(nearest.begin(), nearest.end()) - nearest.begin());
  }
  return out;
}

PoseCaseResult run_pose_case(std::span<const Vec3d> template_rest, std::span<const Vec3d> pose,
                             std::span<const Tri> triangles, const PoseCaseOptions& options, const FitOptions& fit) {
  PoseCaseResult result;
  const HalfedgeMesh mesh(pose.size(), triangles);
  std::vector<FitView> views;
  for (double azimuth : options.azimuths_deg) {
    FitView view;
    const Camera camera = pose_camera(pose, azimuth, options);
    view.contours = silhouette_contours(pose, triangles, mesh, camera);
    view.features = pick_features(template_rest, pose, triangles, camera, options.features);
    views.push_back(std::move(view));
  }
  const FitResult r = fit_contours(template_rest, triangles, views, fit);
  result.error_before = aligned_vertex_error(template_rest, pose);
  result.error_after = aligned_vertex_error(r.positions, pose);
  result.rounds = r.rounds.size();
  result.seconds = r.seconds;
  for (std::size_t v = 0; v < views.size(); ++v) {
    PoseCaseView pv;
    pv.distance = r.distance[v];
    pv.correspondence = score_correspondence(views[v].contours, r.samples[v], r.assigned[v], pose);
    for (const Contour& c : views[v].contours.contours) pv.contour_points += c.points.size();
    pv.features = views[v].features.size();
    result.views.push_back(pv);
  }
  result.fitted = r.positions;
  return result;
}

}  // namespace boneless::contours
