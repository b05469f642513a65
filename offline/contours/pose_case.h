// The contour-fitting benchmark of issue 21 ("there is no public contour benchmark with 3D truth,
// so make one"): a pose with the template's own connectivity is seen from one or more cameras,
// its silhouette contours extracted as `boneless contours` does, a few user points taken at
// projected pose vertices, the template fitted, and the fit scored per vertex against the pose.
#pragma once

#include <span>
#include <vector>

#include "offline/contours/fit.h"
#include "offline/contours/scoring.h"

namespace boneless::contours {

struct PoseCaseOptions {
  int image_size = 512;
  double fov_y_deg = 30.0;
  // Camera directions around the up axis (y): 0 looks from +x (a quadruped's side), 90 from +z.
  std::vector<double> azimuths_deg = {0.0};
  double margin = 1.3;         // the pose's bounding-box diagonal spans 1/margin of the image height
  std::size_t features = 8;    // user points per view
};

// A camera looking at the centre of the pose's bounding box from the given azimuth, up = +y.
Camera pose_camera(std::span<const Vec3d> pose, double azimuth_deg, const PoseCaseOptions& options);

// The user's points: template vertices picked by farthest-point sampling on the template (so
// they land on extremities: paws, tail, ears, nose), kept where the pose shows them to the
// camera, each at its pose vertex's pixel.
std::vector<FeaturePair> pick_features(std::span<const Vec3d> template_rest, std::span<const Vec3d> pose,
                                       std::span<const Tri> triangles, const Camera& camera, std::size_t count);

struct PoseCaseView {
  ContourDistance distance;            // after the fit
  CorrespondenceScore correspondence;  // last round's assignments (before many-to-one) against the pose
  std::size_t contour_points = 0;
  std::size_t features = 0;
};

struct PoseCaseResult {
  double error_before = 0.0;  // template vs pose, similarity-aligned, fraction of the diagonal
  double error_after = 0.0;   // fitted template vs pose, same
  std::vector<PoseCaseView> views;
  std::size_t rounds = 0;
  double seconds = 0.0;       // the fit alone
  std::vector<Vec3d> fitted;
};

// Runs the case. template_rest and pose share `triangles`.
PoseCaseResult run_pose_case(std::span<const Vec3d> template_rest, std::span<const Vec3d> pose,
                             std::span<const Tri> triangles, const PoseCaseOptions& options,
                             const FitOptions& fit = {});

}  // namespace boneless::contours
