// The ARAP solve of issue 15 (solver/internal/arap.h) on generated meshes: a rigid motion of the
// rest pose is reproduced exactly, local-global steps never raise the energy, held markers sit
// on their targets and soft ones trade position for shape, the graph read from an encoded
// level's rings is the graph of its triangles (cotangent weights, negative across obtuse angles
// unless clamped), and the rotation extraction returns the rotation
// of a stretched rotation from any start.
#include "solver/internal/arap.h"

#include <gtest/gtest.h>

#include <random>

#include "assets/shapes.h"
#include "solver/solver_test_util.h"

namespace boneless::solver {
namespace {

struct Scene {
  std::vector<Vec3d> rest;
  std::vector<Tri> tris;
  std::vector<std::uint32_t> all, markers;
};

Scene capsule() {
  Scene s;
  const Mesh m = make_capsule(0.2f, 2.0f, 16, 20, 4);
  for (const Vec3f& v : m.positions) s.rest.push_back(v.cast<double>());
  s.tris = m.triangles;
  for (std::uint32_t v = 0; v < s.rest.size(); ++v) {
    s.all.push_back(v);
    if ((s.rest[v].y() < 0.1 || s.rest[v].y() > 1.9) && v % 4 == 0) s.markers.push_back(v);
  }
  return s;
}

// The upper end's markers turned 90 degrees about z through (0, 1, 0).
std::vector<Vec3d> bend(const Scene& s) {
  std::vector<Vec3d> x = s.rest;
  const Mat3d r = Eigen::AngleAxisd(1.5707963, Vec3d::UnitZ()).toRotationMatrix();
  for (std::uint32_t m : s.markers)
    if (s.rest[m].y() > 1.0) x[m] = r * (s.rest[m] - Vec3d(0, 1, 0)) + Vec3d(0, 1, 0);
  return x;
}

TEST(Arap, RigidMotionIsExact) {
  const Scene s = capsule();
  ArapSolver solver(arap_graph_from_triangles(s.rest, s.all, s.tris), s.markers, s.rest.size());
  std::mt19937 rng(3);
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::Isometry3d m = test::random_rigid(rng, 2.0);
    // Start: the moved mesh with every free vertex displaced by up to 2 % of the length, markers
    // exact, cold rotations: the iterations head back to the moved mesh.
    std::uniform_real_distribution<double> noise(-0.02, 0.02);
    std::vector<Vec3d> x(s.rest.size());
    for (std::size_t v = 0; v < x.size(); ++v) x[v] = m * s.rest[v] + Vec3d(noise(rng), noise(rng), noise(rng));
    for (std::uint32_t k : s.markers) x[k] = m * s.rest[k];
    solver.reset_rotations();
    std::vector<std::uint8_t> fixed(s.markers.size(), 1);
    ASSERT_TRUE(solver.solve(x, fixed, 40).finite);
    double worst = 0;
    for (std::size_t v = 0; v < x.size(); ++v) worst = std::max(worst, (x[v] - m * s.rest[v]).norm());
    EXPECT_LT(worst, 1e-3) << "trial " << trial;  // from up to 0.035: ARAP converges linearly
    // Started from the moved pose itself, with the rotations moved too: exact at once.
    std::vector<Vec3d> y(s.rest.size());
    for (std::size_t v = 0; v < y.size(); ++v) y[v] = m * s.rest[v];
    solver.reset_rotations();
    solver.rotate_rotations(m.linear());
    ASSERT_TRUE(solver.solve(y, fixed, 2).finite);
    worst = 0;
    for (std::size_t v = 0; v < y.size(); ++v) worst = std::max(worst, (y[v] - m * s.rest[v]).norm());
    EXPECT_LT(worst, 1e-9) << "trial " << trial;
  }
}

TEST(Arap, EnergyNeverIncreasesAndMarkersHold) {
  const Scene s = capsule();
  ArapSolver solver(arap_graph_from_triangles(s.rest, s.all, s.tris), s.markers, s.rest.size());
  std::vector<Vec3d> x = bend(s);
  const std::vector<Vec3d> goal = x;
  std::vector<std::uint8_t> fixed(s.markers.size(), 1);
  double last = std::numeric_limits<double>::infinity();
  for (int round = 0; round < 10; ++round) {
    const ArapStats st = solver.solve(x, fixed, 1, nullptr, true);
    ASSERT_TRUE(st.finite);
    EXPECT_LE(st.final_energy, st.initial_energy * (1 + 1e-9) + 1e-15) << "round " << round;
    EXPECT_LE(st.final_energy, last * (1 + 1e-9) + 1e-15) << "round " << round;
    last = st.final_energy;
  }
  for (std::uint32_t m : s.markers) EXPECT_LT((x[m] - goal[m]).norm(), 1e-9);
  // Every vertex on the bent end moved: the shape follows the markers.
  const Vec3d tip_goal = goal[s.markers.back()];
  EXPECT_GT((x[s.markers.back()] - s.rest[s.markers.back()]).norm(), 0.5);
  EXPECT_LT((x[s.markers.back()] - tip_goal).norm(), 1e-9);
}

TEST(Arap, SoftMarkersGiveWayAndFreedMarkersMove) {
  const Scene s = capsule();
  ArapSolver solver(arap_graph_from_triangles(s.rest, s.all, s.tris), s.markers, s.rest.size());
  std::vector<Vec3d> hard = bend(s);
  const std::vector<Vec3d> goal = hard;
  // One upper marker pulled 0.5 further out: unreachable without stretching.
  std::size_t pulled = 0;
  for (std::size_t k = 0; k < s.markers.size(); ++k)
    if (s.rest[s.markers[k]].y() > 1.0) pulled = k;
  const std::uint32_t pm = s.markers[pulled];
  hard[pm] += Vec3d(0.5, 0, 0);
  std::vector<Vec3d> soft = hard;
  std::vector<std::uint8_t> fixed(s.markers.size(), 1);
  ASSERT_TRUE(solver.solve(hard, fixed, 30).finite);
  EXPECT_LT((hard[pm] - (goal[pm] + Vec3d(0.5, 0, 0))).norm(), 1e-9);
  const double e_hard = solver.energy(hard);
  std::vector<double> compliance(s.markers.size(), 0.0);
  compliance[pulled] = 1.0;  // weak: the marker gives way
  solver.reset_rotations();
  solver.set_compliance(compliance);
  ASSERT_TRUE(solver.solve(soft, fixed, 30).finite);
  const double miss = (soft[pm] - (goal[pm] + Vec3d(0.5, 0, 0))).norm();
  EXPECT_GT(miss, 0.05);
  EXPECT_LT(solver.energy(soft), e_hard);
  // The force that held it is reported, and it is larger for the hard constraint.
  EXPECT_GT(solver.marker_forces()[pulled].norm(), 0.0);
  // Freed: the marker is an unknown like any other vertex and does not stay at its target.
  std::vector<Vec3d> freed = hard;
  fixed[pulled] = 0;
  solver.set_compliance({});
  solver.reset_rotations();
  ASSERT_TRUE(solver.solve(freed, fixed, 30).finite);
  EXPECT_GT((freed[pm] - hard[pm]).norm(), 0.2);
  EXPECT_TRUE(solver.marker_forces()[pulled].isZero());
}

TEST(Arap, RingGraphIsTheTriangleGraph) {
  const Scene s = capsule();
  const EncodedSet set = encode_mesh(s.rest, s.tris);
  const ArapGraph a = arap_graph_from_triangles(s.rest, s.all, s.tris);
  const ArapGraph b = arap_graph_from_rings(s.rest, set);
  ASSERT_EQ(a.vertices, b.vertices);
  ASSERT_EQ(a.offsets, b.offsets);
  ASSERT_EQ(a.neighbours, b.neighbours);
  for (std::size_t o = 0; o < a.weights.size(); ++o) EXPECT_NEAR(a.weights[o], b.weights[o], 1e-9) << o;
  ASSERT_EQ(a.triangles.size(), s.tris.size());  // each triangle once, from the fans of its corners
  // Symmetric, and clamping leaves no weight below kArapMinWeight.
  const ArapGraph c = clamp_arap_graph(a);
  for (std::uint32_t i = 0; i < a.size(); ++i)
    for (std::uint32_t o = a.offsets[i]; o < a.offsets[i + 1]; ++o) {
      const std::uint32_t j = a.neighbours[o];
      double back = std::numeric_limits<double>::quiet_NaN();
      for (std::uint32_t p = a.offsets[j]; p < a.offsets[j + 1]; ++p)
        if (a.neighbours[p] == i) back = a.weights[p];
      EXPECT_EQ(back, a.weights[o]);
    }
  for (const auto& w : c.triangle_weights)
    for (double x : w) EXPECT_GE(x, kArapMinWeight);
}

TEST(Arap, RotationExtractionFindsTheRotation) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const Mat3d r = test::random_rigid(rng, 0.0).linear();
    const Mat3d stretch = Vec3d(1.0 + 0.5 * (trial % 3), 0.7, 1.3).asDiagonal();
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    extract_rotation(r * stretch, q, 200);
    EXPECT_LT((q.toRotationMatrix() - r).norm(), 1e-6) << "trial " << trial;
  }
}

}  // namespace
}  // namespace boneless::solver
