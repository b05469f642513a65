// Real meshes from ../shared/data (label `real`): rigid motions reproduce the moved mesh on a
// closed (camel) and an open (camel head) scan. A 90-degree limb rotation with 16 markers:
// G within 2x of the value measured on 2026-12-21 (kept near the quantity's scale: the
// Laplacian baseline passes a bound of 1e-3 too), and "better than the Laplacian baseline"
// judged by neutral shape metrics (mean edge-length and dihedral change against the rest mesh,
// support/shape_change.h), not by G, the decoder's own objective. Inverted triangles are counted
// by the tests' own judge (support/fold_judge.h) and must equal the product's count.
// - Armadillo: no inverted triangle, the bar.
// - Camel: a known failure (README, "Known limits"): a few triangles invert (slivers on the
//   unmarked right front hoof and beside the moved hind hoof), held at today's count.
#include <gtest/gtest.h>

#include "meshio/mesh_io.h"
#include "solver/decoder.h"
#include "solver/laplacian_baseline.h"
#include "eval/fold_count.h"
#include "solver/solver_test_util.h"
#include "support/fold_judge.h"
#include "support/shape_change.h"
#include "support/test_data.h"

namespace boneless::solver {
namespace {

std::shared_ptr<const Rig> bake_file(const std::string& rel, std::size_t markers, Mesh& mesh) {
  mesh = read_mesh(test::data_file(rel));
  BakeOptions o;
  o.threads = 2;
  return std::make_shared<const Rig>(bake_rig(mesh, test::bindings(test::farthest_points(mesh, markers)), o, rel));
}

void check_rigid(const std::string& rel) {
  Mesh mesh;
  const auto rig = bake_file(rel, 16, mesh);
  Decoder dec(rig);
  std::mt19937 rng(17);
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::Isometry3d m = test::random_rigid(rng, rig->diagonal);
    std::vector<Vec3f> targets;
    for (std::uint32_t v : rig->marker_vertices()) targets.push_back((m * mesh.positions[v].cast<double>()).cast<float>());
    ASSERT_FALSE(dec.decode(targets).fell_back);
    double worst = 0.0;
    for (std::size_t i = 0; i < mesh.vertex_count(); ++i)
      worst = std::max(worst, (dec.positions()[i].cast<double>() - m * mesh.positions[i].cast<double>()).norm());
    EXPECT_LT(worst / rig->diagonal, 1e-6) << rel << " trial " << trial;
  }
}

struct LargeEdit {
  double g = 0.0, g_laplacian = 0.0;
  std::size_t folds = 0;  // the tests' judge
  test::ShapeChange ours, laplacian;
};

// The 90-degree limb edit of `rel` with 16 farthest-point markers, decoded with the player's
// defaults (or `energy`); G bounded by g_bound, folds by the judge equal to the product's count.
LargeEdit check_large_edit(const std::string& rel, double pivot, double g_bound,
                           ShapeEnergy energy = DecoderSettings{}.energy) {
  LargeEdit e;
  Mesh mesh;
  const auto rig = bake_file(rel, 16, mesh);
  const auto targets = test::rotate_limb(mesh, rig->marker_vertices(), pivot);
  DecoderSettings s;
  s.full_energy = true;
  s.threads = 2;
  s.energy = energy;
  Decoder dec(rig, s);
  const FrameReport& r = dec.decode(targets);
  EXPECT_FALSE(r.fell_back) << r.reason;
  const std::vector<Vec3d> lap = laplacian_deform(*rig, targets);
  e.g = r.energy;
  e.g_laplacian = dec.full_energy(lap);
  std::vector<Vec3f> lap_file(mesh.vertex_count());
  for (std::size_t i = 0; i < lap_file.size(); ++i) lap_file[i] = lap[rig->file_to_welded[i]].cast<float>();
  const test::ShapeChangeMeter meter(mesh.positions, mesh.triangles);
  e.ours = meter.measure(dec.positions());
  e.laplacian = meter.measure(lap_file);
  e.folds = test::count_inverted(mesh.positions, dec.positions(), mesh.triangles);
  EXPECT_EQ(eval::FoldCounter(mesh.positions, mesh.triangles).inverted(dec.positions()).size(), e.folds)
      << "the product's fold count and the tests' judge disagree";
  std::cout << "[ " << rel << " " << mesh.vertex_count() << " V, 16 markers, limb 90 deg, "
            << (energy == ShapeEnergy::kArap ? "ARAP" : "G") << " decode ] G = " << e.g << " (" << r.ms_total << " ms, "
            << r.iterations << " steps), Laplacian G = " << e.g_laplacian
            << "; edge change " << e.ours.edge << " (Laplacian " << e.laplacian.edge << "), dihedral change "
            << e.ours.dihedral << " rad (Laplacian " << e.laplacian.dihedral << "); inverted " << e.folds << " of "
            << mesh.triangle_count() << "\n";
  EXPECT_LE(e.g, g_bound);
  ::testing::Test::RecordProperty("mean_value_G", std::to_string(e.g));
  ::testing::Test::RecordProperty("laplacian_G", std::to_string(e.g_laplacian));
  ::testing::Test::RecordProperty("inverted_triangles", std::to_string(e.folds));
  return e;
}

TEST(RealMesh, RigidMotionClosedCamel) {
  BONELESS_REQUIRE_DATA("meshes/cgal/camel.off");
  check_rigid("meshes/cgal/camel.off");
}

TEST(RealMesh, RigidMotionOpenCamelHead) {
  BONELESS_REQUIRE_DATA("meshes/libigl-tutorial-data/camelhead.off");
  check_rigid("meshes/libigl-tutorial-data/camelhead.off");
}

// The bar (issue 15): no inverted triangle, and edge-length and dihedral change below the
// Laplacian's. Met by the default ARAP decode (2026-12-21: 0 inverted, edge change 0.41x and
// dihedral change 0.64x the Laplacian's). Eq. 6.3's G decoder (kMeanValue, the default until
// then) inverted 5 here, with edge change 1.03x and dihedral 1.46x the Laplacian's: switched back
// to it, this test fails, and the second half shows G's folds are still there. G of the ARAP
// result: 3.2e-4 (it does not minimise G); bounded at 2x.
TEST(RealMesh, LargeEditCamelFlipsNothing) {
  BONELESS_REQUIRE_DATA("meshes/cgal/camel.off");
  const LargeEdit e = check_large_edit("meshes/cgal/camel.off", 0.4, 2.0 * 3.2e-4);
  EXPECT_EQ(e.folds, 0u);
  EXPECT_LT(e.ours.edge, e.laplacian.edge);
  EXPECT_LT(e.ours.dihedral, e.laplacian.dihedral);
  const LargeEdit g = check_large_edit("meshes/cgal/camel.off", 0.4, 2.0 * 3.2e-4, ShapeEnergy::kMeanValue);
  EXPECT_GT(g.folds, 0u) << "eq. 6.3's G no longer folds the camel: the ARAP default may not be needed here";
}

TEST(RealMesh, LargeEditArmadillo) {
  BONELESS_REQUIRE_DATA("meshes/cgal/armadillo.off");
  // G: 8.2e-6 at 3ab2a9d, 5.0e-5 with issue 15's decoder in progress (2026-12-21); 2x the larger.
  const LargeEdit e = check_large_edit("meshes/cgal/armadillo.off", 0.4, 2.0 * 5.0e-5);
  EXPECT_EQ(e.folds, 0u);
  EXPECT_LT(e.ours.edge, e.laplacian.edge);
  EXPECT_LT(e.ours.dihedral, e.laplacian.dihedral);
}

}  // namespace
}  // namespace boneless::solver
