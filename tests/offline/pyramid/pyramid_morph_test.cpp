// Morphing by interpolated pyramid coordinates: the ends are the inputs, a shape morphed into
// itself stays put, and a shape morphed into a rotated copy of itself keeps its size and
// volume in between, where linear interpolation shrinks it.
#include "offline/pyramid/pyramid_morph.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "offline/pyramid/pyramid_test_meshes.h"

namespace boneless::pyramid {
namespace {

using test::TestMesh;

TEST(PyramidMorph, EndsAreTheInputsAndSelfMorphStays) {
  const TestMesh capsule = test::capsule_mesh();
  const auto frames = morph(capsule.positions, capsule.positions, capsule.triangles, {.frames = 4});
  ASSERT_EQ(frames.size(), 4u);
  for (const auto& f : frames) EXPECT_LT(test::rms_distance(f, capsule.positions), 1e-9);
}

TEST(PyramidMorph, RotatedCopyKeepsVolumeWhereLinearShrinks) {
  const TestMesh sphere = test::sphere_mesh(2);
  // An ellipsoid, and the same ellipsoid turned by 120 degrees.
  std::vector<Vec3d> a;
  for (const Vec3d& p : sphere.positions) a.emplace_back(2.0 * p.x(), 0.7 * p.y(), 0.5 * p.z());
  const Mat3d r = Eigen::AngleAxisd(2.0944, Vec3d::UnitZ()).toRotationMatrix();
  std::vector<Vec3d> b;
  for (const Vec3d& p : a) b.push_back(r * p);
  std::vector<MorphFrameReport> report;
  const auto frames = morph(a, b, sphere.triangles, {.frames = 5}, &report);
  const auto linear = linear_morph(a, b, 5);
  const double volume = signed_volume(a, sphere.triangles);
  ASSERT_GT(volume, 0);
  EXPECT_EQ(frames.front(), a);
  EXPECT_EQ(frames.back(), b);
  for (std::size_t k = 1; k + 1 < frames.size(); ++k) {
    const double vp = signed_volume(frames[k], sphere.triangles) / volume;
    const double vl = signed_volume(linear[k], sphere.triangles) / volume;
    EXPECT_NEAR(vp, 1.0, 0.02) << "frame " << k;
    EXPECT_LT(vl, 0.9) << "frame " << k;  // the linear blend of a turned ellipsoid flattens
    // The in-between is the ellipsoid turned part of the way: congruent to a.
    std::vector<Vec3d> aligned = a;
    align_rigidly(aligned, frames[k]);
    EXPECT_LT(test::rms_distance(aligned, frames[k]), 0.01) << "frame " << k;
    EXPECT_GT(report[k].t, 0.0);
  }
}

TEST(PyramidMorph, AlignRigidlyRecoversARigidMotion) {
  const TestMesh capsule = test::capsule_mesh();
  const Mat3d r = Eigen::AngleAxisd(0.7, Vec3d(1, 2, 3).normalized()).toRotationMatrix();
  std::vector<Vec3d> target;
  for (const Vec3d& p : capsule.positions) target.push_back(r * p + Vec3d(1, 2, 3));
  std::vector<Vec3d> x = capsule.positions;
  align_rigidly(x, target);
  EXPECT_LT(test::rms_distance(x, target), 1e-9);
}

}  // namespace
}  // namespace boneless::pyramid
