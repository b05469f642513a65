// Gauss-Newton on the mean-value energy: G never increases, the fixed-Hessian rule converges
// (more slowly than exact Gauss-Newton), freed markers are unknowns, and the multiresolution
// decode's G is printed beside the full-resolution G that Gauss-Newton reaches from it (the
// factor was 3.3 before held markers' terms were in G and 24 since, 2026-12-14: the sweeps with
// the markers attached trade G for error against ground truth; see BENCHMARKS.md). Asserted: G
// and the factor within 2x of those values, and the reference no worse.
#include "solver/internal/gauss_newton.h"

#include <gtest/gtest.h>

#include "assets/shapes.h"
#include "solver/decoder.h"
#include "solver/humanoid_scene.h"
#include "solver/reference_solve.h"
#include "solver/solver_test_util.h"

namespace boneless::solver {
namespace {

struct Problem {
  std::vector<Vec3d> rest, start;
  std::vector<Tri> tris;
  std::vector<std::uint32_t> markers;
  EncodedSet set;
};

// A capsule with markers at both ends; one end is bent by 90 degrees, the start is the rest
// shape with the markers moved (a hard start for the solver).
Problem bent_capsule() {
  Problem p;
  const Mesh m = make_capsule(0.2f, 2.0f, 16, 20, 4);
  for (const Vec3f& v : m.positions) p.rest.push_back(v.cast<double>());
  p.tris = m.triangles;
  p.set = encode_mesh(p.rest, p.tris);
  p.start = p.rest;
  const Mat3d r = Eigen::AngleAxisd(1.5707963, Vec3d::UnitZ()).toRotationMatrix();
  for (std::uint32_t v = 0; v < p.rest.size(); ++v) {
    if (p.rest[v].y() < 0.05 || p.rest[v].y() > 1.95) {
      if (p.markers.size() < 60 && (v % 3 == 0)) p.markers.push_back(v);
    }
  }
  for (std::uint32_t v : p.markers)
    if (p.rest[v].y() > 1.0) p.start[v] = r * (p.rest[v] - Vec3d(0, 1.0, 0)) + Vec3d(0, 1.0, 0);
  return p;
}

TEST(GaussNewton, EnergyNeverIncreasesAndExactConvergesFaster) {
  Problem p = bent_capsule();
  GaussNewtonSolver solver(p.set, p.markers, p.rest.size());
  std::vector<std::uint8_t> fixed(p.markers.size(), 1);
  GaussNewtonStats stats[2];
  for (int mode = 0; mode < 2; ++mode) {
    std::vector<Vec3d> x = p.start;
    GaussNewtonOptions o;
    o.mode = mode == 0 ? HessianMode::kFixed : HessianMode::kExact;
    o.max_iterations = 10;
    o.relative_tolerance = 0.0;
    stats[mode] = solver.solve(x, fixed, o);
    ASSERT_TRUE(stats[mode].finite);
    for (std::size_t i = 1; i < stats[mode].history.size(); ++i)
      EXPECT_LE(stats[mode].history[i], stats[mode].history[i - 1]) << "mode " << mode << " step " << i;
    EXPECT_LT(stats[mode].final_energy, 0.5 * stats[mode].initial_energy);
    for (std::uint32_t v : p.markers) EXPECT_EQ(x[v], p.start[v]) << "fixed markers do not move";
  }
  std::cout << "[ bent capsule, 10 iterations ] G: start " << stats[0].initial_energy << ", fixed Hessian "
            << stats[0].final_energy << ", exact Gauss-Newton " << stats[1].final_energy << "\n";
  EXPECT_LT(stats[1].final_energy, stats[0].final_energy);
}

constexpr double kFreedDrop = 7200.0;  // G's drop at 3ab2a9d (printed)

TEST(GaussNewton, FreedMarkersBecomeUnknowns) {
  Problem p = bent_capsule();
  GaussNewtonSolver solver(p.set, p.markers, p.rest.size());
  std::vector<std::uint8_t> fixed(p.markers.size(), 1);
  // Free a third of the markers and give them a bad start: they must move, G must fall.
  std::vector<Vec3d> x = p.start;
  for (std::size_t k = 0; k < p.markers.size(); k += 3) {
    fixed[k] = 0;
    x[p.markers[k]] += Vec3d(0.3, 0.0, 0.0);
  }
  const std::vector<Vec3d> before = x;
  GaussNewtonOptions o;
  o.max_iterations = 20;
  const GaussNewtonStats s = solver.solve(x, fixed, o);
  std::cout << "[ bent capsule, a third of the markers freed ] G " << s.initial_energy << " -> " << s.final_energy
            << " (" << s.initial_energy / s.final_energy << "x lower)\n";
  // G drops 7,200x at 3ab2a9d and 48,000x with issue 15's decoder in progress (2026-12-21);
  // asserted: at least half of the smaller drop (it was only "halves").
  EXPECT_LT(s.final_energy, s.initial_energy / (0.5 * kFreedDrop));
  for (std::size_t k = 0; k < p.markers.size(); ++k) {
    if (fixed[k])
      EXPECT_EQ(x[p.markers[k]], before[p.markers[k]]);
    else
      EXPECT_GT((x[p.markers[k]] - before[p.markers[k]]).norm(), 1e-3);
  }
}

constexpr double kMultiresG = 1.8e-4, kMultiresFactor = 24.0;

TEST(GaussNewton, MultiresolutionDecodeIsCloseToTheConvergedFullResolutionEnergy) {
  const auto scene = test::make_humanoid_scene(5000);
  auto rig = std::make_shared<const Rig>(bake_rig(scene.mesh, scene.markers, {}));
  DecoderSettings s;
  s.full_energy = true;
  Decoder dec(rig, s);
  const auto targets = scene.targets(0.7);
  const FrameReport r = dec.decode(targets);
  // Reference: 150 steps of full-resolution Gauss-Newton from the decode.
  std::vector<Vec3d> start(dec.welded_positions().begin(), dec.welded_positions().end());
  ReferenceOptions ro;
  ro.max_iterations = 150;
  const ReferenceResult ref = reference_solve(*rig, targets, {}, start, ro);
  for (std::size_t i = 1; i < ref.stats.history.size(); ++i) ASSERT_LE(ref.stats.history[i], ref.stats.history[i - 1]);
  std::cout << "[ humanoid 5K walk t=0.7 ] multiresolution G = " << r.energy << " (" << r.ms_total
            << " ms), full-resolution GN G = " << ref.energy << " after " << ref.stats.iterations
            << " iterations; factor " << r.energy / ref.energy << "\n";
  // G and the factor (printed) within 2x of the values at 385664a-3ab2a9d, 1.8e-4 and 24 (issue
  // 15's decoder in progress gives 4.5e-5 and 2.1, 2026-12-21). Before, G was bounded by 1e-3,
  // which the Laplacian baseline meets too, and ref <= decode, true by construction.
  EXPECT_LE(r.energy, 2.0 * kMultiresG);
  EXPECT_LE(r.energy / ref.energy, 2.0 * kMultiresFactor);
  EXPECT_LE(ref.energy, r.energy);
}

}  // namespace
}  // namespace boneless::solver
