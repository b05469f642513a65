// Real meshes from ../shared/data (label `real`): rigid motions reproduce the moved mesh on a
// closed (camel) and an open (camel head) scan, and a 90-degree limb rotation decodes with
// G <= 1e-3, with the linear Laplacian baseline's G printed beside it.
// - Armadillo: no flipped triangle, and the Laplacian's G at least 10x ours (51x on 2026-12-16),
//   the bar in full.
// - Camel: a few triangles flip (3 of 19,536, 2026-12-16; bounded here at 0.1 %), slivers on the
//   unmarked right front hoof and beside the moved hind hoof, and the Laplacian's G is only 1.2x
//   ours. The folds are G's own: see LargeEditCamelFoldsNoMoreThanTheConvergedEnergy.
#include <gtest/gtest.h>

#include "meshio/mesh_io.h"
#include "solver/decoder.h"
#include "solver/laplacian_baseline.h"
#include "solver/reference_solve.h"
#include "solver/solver_test_util.h"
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

// max_fold_fraction: flipped triangles allowed, as a fraction of the triangles; laplacian_ratio:
// the least Laplacian G / mean-value G.
void check_large_edit(const std::string& rel, double pivot, double max_fold_fraction, double laplacian_ratio) {
  Mesh mesh;
  const auto rig = bake_file(rel, 16, mesh);
  const auto targets = test::rotate_limb(mesh, rig->marker_vertices(), pivot);
  DecoderSettings s;
  s.full_energy = true;
  Decoder dec(rig, s);
  const FrameReport& r = dec.decode(targets);
  ASSERT_FALSE(r.fell_back) << r.reason;
  const double g_lap = dec.full_energy(laplacian_deform(*rig, targets));
  const std::size_t folds = test::count_folds(mesh.positions, dec.positions(), mesh.triangles);
  std::cout << "[ " << rel << " " << mesh.vertex_count() << " V, 16 markers, limb 90 deg ] mean-value G = " << r.energy
            << " (" << r.ms_total << " ms, " << r.iterations << " GN steps), Laplacian G = " << g_lap
            << ", folds = " << folds << "\n";
  EXPECT_LE(r.energy, 1e-3);
  EXPECT_LE(double(folds), max_fold_fraction * double(mesh.triangle_count()));
  EXPECT_GE(g_lap, laplacian_ratio * r.energy);
  ::testing::Test::RecordProperty("mean_value_G", std::to_string(r.energy));
  ::testing::Test::RecordProperty("laplacian_G", std::to_string(g_lap));
  ::testing::Test::RecordProperty("flipped_triangles", std::to_string(folds));
}

TEST(RealMesh, RigidMotionClosedCamel) {
  BONELESS_REQUIRE_DATA("meshes/cgal/camel.off");
  check_rigid("meshes/cgal/camel.off");
}

TEST(RealMesh, RigidMotionOpenCamelHead) {
  BONELESS_REQUIRE_DATA("meshes/libigl-tutorial-data/camelhead.off");
  check_rigid("meshes/libigl-tutorial-data/camelhead.off");
}

TEST(RealMesh, LargeEditCamel) {
  BONELESS_REQUIRE_DATA("meshes/cgal/camel.off");
  check_large_edit("meshes/cgal/camel.off", 0.4, 1e-3, 1.0);
}

// The flipped triangles of the camel's edit sit in a minimum of G itself, not in how the decoder
// approaches it: full-resolution Gauss-Newton run from the decode lowers G by about 5x and still
// flips as many or more (2026-12-16: decode 3, after 400 steps 5; after 3000 steps, G 2.6e-5, the
// local-frame count of prep/fold_count.h goes from 8 to 12). Asserted: the decoder flips no more
// than that minimum (+1), so a decoder change that adds folds of its own fails here.
TEST(RealMesh, LargeEditCamelFoldsNoMoreThanTheConvergedEnergy) {
  BONELESS_REQUIRE_DATA("meshes/cgal/camel.off");
  Mesh mesh;
  const auto rig = bake_file("meshes/cgal/camel.off", 16, mesh);
  const auto targets = test::rotate_limb(mesh, rig->marker_vertices(), 0.4);
  DecoderSettings s;
  s.full_energy = true;
  s.threads = 2;
  Decoder dec(rig, s);
  const FrameReport& r = dec.decode(targets);
  ASSERT_FALSE(r.fell_back) << r.reason;
  const std::size_t decoded = test::count_folds(mesh.positions, dec.positions(), mesh.triangles);
  const std::vector<Vec3d> start(dec.welded_positions().begin(), dec.welded_positions().end());
  ReferenceOptions ro;
  ro.max_iterations = 400;
  ro.threads = 2;
  const ReferenceResult ref = reference_solve(*rig, targets, {}, start, ro);
  std::vector<Vec3f> converged(mesh.vertex_count());
  for (std::size_t i = 0; i < converged.size(); ++i) converged[i] = ref.positions[rig->file_to_welded[i]].cast<float>();
  const std::size_t minimum = test::count_folds(mesh.positions, converged, mesh.triangles);
  std::cout << "[ camel limb 90 deg ] decode G = " << r.energy << ", folds " << decoded << "; full-resolution GN from it, "
            << ref.stats.iterations << " steps: G = " << ref.energy << ", folds " << minimum << "\n";
  EXPECT_LT(ref.energy, 0.5 * r.energy);
  EXPECT_LE(decoded, minimum + 1);
}

TEST(RealMesh, LargeEditArmadillo) {
  BONELESS_REQUIRE_DATA("meshes/cgal/armadillo.off");
  check_large_edit("meshes/cgal/armadillo.off", 0.4, 0.0, 10.0);
}

}  // namespace
}  // namespace boneless::solver
