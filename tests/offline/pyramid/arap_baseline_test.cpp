// The ARAP baseline (eval/arap_baseline.h): handles met, the energy never rises, a rigid motion
// of the handles moves the mesh rigidly, and the warm start continues where the last call left.
#include "eval/arap_baseline.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "offline/pyramid/pyramid_test_meshes.h"

namespace boneless::eval {
namespace {

using test::TestMesh;

std::vector<std::uint32_t> ends_and_middle(const TestMesh& m) {
  std::uint32_t lo = 0, hi = 0, mid = 0;
  for (std::uint32_t v = 0; v < m.positions.size(); ++v) {
    if (m.positions[v].z() < m.positions[lo].z()) lo = v;
    if (m.positions[v].z() > m.positions[hi].z()) hi = v;
    // Off the axis, so the three handles fix the twist about it too.
    if (std::abs(m.positions[v].z()) - m.positions[v].x() < std::abs(m.positions[mid].z()) - m.positions[mid].x())
      mid = v;
  }
  return {lo, hi, mid};
}

TEST(ArapBaseline, EnergyNeverRisesAndHandlesAreMet) {
  const TestMesh capsule = test::capsule_mesh();
  const auto handles = ends_and_middle(capsule);
  ArapDeformer arap(capsule.positions, capsule.triangles, handles);
  std::vector<Vec3d> targets;
  for (std::uint32_t h : handles) targets.push_back(capsule.positions[h]);
  targets[1] += Vec3d(0.8, 0, -0.3);  // swing the top
  ArapReport report;
  const std::vector<Vec3d> x = arap.deform(targets, 60, 0.0, &report);
  ASSERT_GE(report.iterations, 5);
  for (std::size_t k = 1; k < report.energy.size(); ++k)
    EXPECT_LE(report.energy[k], report.energy[k - 1] * (1 + 1e-12)) << k;
  EXPECT_LT(report.energy.back(), 0.9 * report.energy.front());
  for (std::size_t k = 0; k < handles.size(); ++k) EXPECT_EQ(x[handles[k]], targets[k]);
  // Warm start: a second call goes on from the first result and does not get worse.
  ArapReport again;
  arap.deform(targets, 5, 0.0, &again);
  EXPECT_LE(again.energy.back(), report.energy.back() * (1 + 1e-9));
}

TEST(ArapBaseline, RigidMotionOfTheHandlesIsRigid) {
  const TestMesh capsule = test::capsule_mesh();
  const auto handles = ends_and_middle(capsule);
  ArapDeformer arap(capsule.positions, capsule.triangles, handles);
  const Mat3d r = Eigen::AngleAxisd(0.9, Vec3d(0.2, 1, 0.1).normalized()).toRotationMatrix();
  std::vector<Vec3d> targets, truth;
  for (std::uint32_t h : handles) targets.push_back(r * capsule.positions[h] + Vec3d(1, 0, 0));
  for (const Vec3d& p : capsule.positions) truth.push_back(r * p + Vec3d(1, 0, 0));
  // ARAP converges slowly from the linear start (which shrinks the turned capsule); warm-started
  // calls go on from the last result.
  const double first = test::rms_distance(arap.deform(targets, 300, 0.0), truth);
  const double second = test::rms_distance(arap.deform(targets, 300, 0.0), truth);
  EXPECT_LT(second, 0.2 * first);
  EXPECT_LT(second, 1e-2);  // 0.4 % of the capsule's diagonal
}

TEST(ArapBaseline, NonManifoldAndIsolatedVerticesAreFine) {
  const TestMesh book = test::book_mesh();
  ArapDeformer arap(book.positions, book.triangles, std::vector<std::uint32_t>{0, 3});
  const std::vector<Vec3d> x = arap.deform(std::vector<Vec3d>{Vec3d(0, 0, -0.5), book.positions[3]});
  for (const Vec3d& p : x) EXPECT_TRUE(p.allFinite());
  EXPECT_EQ(x.back(), book.positions.back());  // on no triangle: stays
}

}  // namespace
}  // namespace boneless::eval
