// The chapter 5.1 deformation solve: handles are met, every vertex as a handle returns the
// handles, a rigid motion of the handles moves the mesh rigidly, the residual falls over the
// rounds, and boundary / non-manifold meshes solve to finite positions.
#include "offline/pyramid/pyramid_solve.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <numeric>

#include "offline/pyramid/pyramid_test_meshes.h"

namespace boneless::pyramid {
namespace {

using test::TestMesh;

// Handles: the vertices with the extreme z and a few spread between.
std::vector<std::uint32_t> spread_handles(const TestMesh& m, std::size_t count) {
  std::vector<std::uint32_t> order(m.positions.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return m.positions[a].z() < m.positions[b].z() || (m.positions[a].z() == m.positions[b].z() && a < b);
  });
  std::vector<std::uint32_t> out;
  for (std::size_t k = 0; k < count; ++k) out.push_back(order[k * (order.size() - 1) / (count - 1)]);
  return out;
}

TEST(PyramidSolve, AllVerticesAsHandlesReturnsThem) {
  const TestMesh sphere = test::sphere_mesh(1);
  std::vector<std::uint32_t> all(sphere.positions.size());
  std::iota(all.begin(), all.end(), 0u);
  Solver solver(sphere.positions, sphere.triangles, all);
  std::vector<Vec3d> targets;
  for (const Vec3d& p : sphere.positions) targets.push_back(1.7 * p + Vec3d(0.1 * p.y(), 0, 0.3));
  SolveReport report;
  const std::vector<Vec3d> x = solver.solve(targets, {}, {}, &report);
  ASSERT_EQ(x.size(), targets.size());
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_EQ(x[i], targets[i]);
  EXPECT_TRUE(report.converged);
}

TEST(PyramidSolve, HandlesAtRestGiveTheRestPose) {
  const TestMesh capsule = test::capsule_mesh();
  const auto handles = spread_handles(capsule, 4);
  Solver solver(capsule.positions, capsule.triangles, handles);
  std::vector<Vec3d> targets;
  for (std::uint32_t h : handles) targets.push_back(capsule.positions[h]);
  const std::vector<Vec3d> x = solver.solve(targets, {}, {});
  EXPECT_LT(test::rms_distance(x, capsule.positions), 1e-9);
  EXPECT_LT(solver.residual(capsule.positions), 1e-12);
}

TEST(PyramidSolve, RigidMotionOfTheHandlesMovesTheMeshRigidly) {
  const TestMesh capsule = test::capsule_mesh();
  const auto handles = spread_handles(capsule, 5);
  Solver solver(capsule.positions, capsule.triangles, handles);
  const Mat3d r = Eigen::AngleAxisd(2.0, Vec3d(1, 1, 0).normalized()).toRotationMatrix();
  const Vec3d t(0.5, -2, 1);
  std::vector<Vec3d> targets, truth;
  for (std::uint32_t h : handles) targets.push_back(r * capsule.positions[h] + t);
  for (const Vec3d& p : capsule.positions) truth.push_back(r * p + t);
  SolveReport report;
  const std::vector<Vec3d> x = solver.solve(targets, {}, {.max_iterations = 200, .tolerance = 1e-6, .rotation_rounds = 20}, &report);
  // The linear solution keeps the rest offsets unrotated; the rotated-offset rounds turn them.
  // A 115-degree turn must come back to well under 1 % of the size.
  EXPECT_LT(test::rms_distance(x, truth), 2e-3 * solver.diagonal()) << report.iterations << " rounds";
  EXPECT_LT(report.residual.back(), 1e-5);
  EXPECT_GT(report.rotation_rounds, 0);
}

TEST(PyramidSolve, ResidualFallsOverTheRounds) {
  // Bend the capsule: its top handles swing sideways by 90 degrees about the middle.
  const TestMesh capsule = test::capsule_mesh();
  const auto handles = spread_handles(capsule, 6);
  Solver solver(capsule.positions, capsule.triangles, handles);
  std::vector<Vec3d> targets;
  const Mat3d r = Eigen::AngleAxisd(1.5708, Vec3d::UnitY()).toRotationMatrix();
  for (std::uint32_t h : handles) {
    const Vec3d p = capsule.positions[h];
    targets.push_back(p.z() > 0.2 ? Vec3d(r * p) : p);
  }
  SolveReport report;
  const std::vector<Vec3d> x = solver.solve(targets, {}, {.max_iterations = 40}, &report);
  ASSERT_GE(report.iterations, 2);
  ASSERT_EQ(report.residual.size(), std::size_t(report.iterations) + 1);
  for (std::size_t k = 1; k < report.residual.size(); ++k)
    EXPECT_LT(report.residual[k], report.residual[k - 1]) << "round " << k;
  EXPECT_LT(report.residual.back(), 0.9 * report.residual.front());
  for (std::size_t k = 0; k < handles.size(); ++k) EXPECT_EQ(x[handles[k]], targets[k]);
  // The limb keeps its length: the distance between the two end handles' neighbourhoods is
  // the bent one, and no edge more than doubles.
  double worst = 0;
  for (const Tri& t : capsule.triangles)
    for (int c = 0; c < 3; ++c) {
      const double rest = (capsule.positions[t[c]] - capsule.positions[t[(c + 1) % 3]]).norm();
      worst = std::max(worst, (x[t[c]] - x[t[(c + 1) % 3]]).norm() / rest);
    }
  EXPECT_LT(worst, 2.0);
}

TEST(PyramidSolve, WarmStartFromTheResultStaysThere) {
  const TestMesh capsule = test::capsule_mesh();
  const auto handles = spread_handles(capsule, 4);
  Solver solver(capsule.positions, capsule.triangles, handles);
  std::vector<Vec3d> targets;
  for (std::uint32_t h : handles) targets.push_back(capsule.positions[h] + Vec3d(0.3 * capsule.positions[h].z(), 0, 0));
  SolveReport first, second;
  const std::vector<Vec3d> x = solver.solve(targets, {}, {}, &first);
  const std::vector<Vec3d> y = solver.solve(targets, x, {}, &second);
  EXPECT_LE(second.residual.back(), first.residual.back());
  EXPECT_LT(test::rms_distance(x, y), 1e-3 * solver.diagonal());
}

TEST(PyramidSolve, BoundaryAndNonManifoldMeshesSolveToFinitePositions) {
  for (const TestMesh& m : {test::grid_mesh(8), test::book_mesh()}) {
    const std::vector<std::uint32_t> handles = {0, std::uint32_t(m.positions.size() / 2)};
    Solver solver(m.positions, m.triangles, handles);
    std::vector<Vec3d> targets = {m.positions[0] + Vec3d(0, 0, 0.2), m.positions[handles[1]]};
    const std::vector<Vec3d> x = solver.solve(targets, {}, {});
    ASSERT_EQ(x.size(), m.positions.size());
    for (const Vec3d& p : x) EXPECT_TRUE(p.allFinite());
    EXPECT_EQ(x[0], targets[0]);
  }
  // The book's unreferenced vertex stays where it was.
  const TestMesh book = test::book_mesh();
  Solver solver(book.positions, book.triangles, std::vector<std::uint32_t>{0});
  const std::vector<Vec3d> x = solver.solve(std::vector<Vec3d>{Vec3d(0, 0, -1)}, {}, {});
  EXPECT_EQ(x.back(), book.positions.back());
}

}  // namespace
}  // namespace boneless::pyramid
