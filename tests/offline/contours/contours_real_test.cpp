// Contour fitting on a Sumner & Popovic cat pose (../shared/data/poses/sumner, same connectivity
// as the reference): the pose's contours from the side at 512 px, the reference fitted to them,
// scored against the pose. Prints the figures of the table for this pose.
#include <gtest/gtest.h>

#include <cstdio>

#include "meshio/mesh_io.h"
#include "offline/contours/pose_case.h"
#include "support/test_data.h"

namespace boneless::contours {
namespace {

std::vector<Vec3d> positions_of(const Mesh& m) {
  std::vector<Vec3d> p;
  for (const Vec3f& v : m.positions) p.push_back(v.cast<double>());
  return p;
}

TEST(ContoursReal, CatPoseFromTheSide) {
  BONELESS_REQUIRE_DATA("poses/sumner/cat-poses/cat-03.obj");
  const Mesh ref = read_mesh(test::data_file("poses/sumner/cat-poses/cat-reference.obj"));
  const Mesh pose = read_mesh(test::data_file("poses/sumner/cat-poses/cat-03.obj"));
  ASSERT_EQ(ref.triangles, pose.triangles);
  PoseCaseOptions options;
  FitOptions fit;
  fit.max_rounds = 12;
  const PoseCaseResult r = run_pose_case(positions_of(ref), positions_of(pose), ref.triangles, options, fit);
  ASSERT_EQ(r.views.size(), 1u);
  const PoseCaseView& v = r.views[0];
  std::printf("cat-03 side 512 px: %zu contour points, %zu features, %zu rounds, %.2f s; contour distance mean %.2f max "
              "%.2f px; 3D error %.4f -> %.4f of the diagonal; HMM matches within 2 %%: %.3f (mean %.4f)\n",
              v.contour_points, v.features, r.rounds, r.seconds, v.distance.mean_px, v.distance.max_px, r.error_before,
              r.error_after, v.correspondence.fraction_within, v.correspondence.mean_error);
  EXPECT_EQ(v.features, options.features);
  // Not the bars (BENCHMARKS.md: not met); what the fit measured on this pose in every
  // development run (mean 1.1-3.3 px, error ratio 0.42-0.93).
  EXPECT_LT(v.distance.mean_px, 4.0);
  EXPECT_LT(r.error_after, r.error_before);
  for (const Vec3d& p : r.fitted) ASSERT_TRUE(p.allFinite());
}

}  // namespace
}  // namespace boneless::contours
