// The ARAP decode (DecoderSettings::energy = kArap, issue 15) on real scans from ../shared/data
// (label `real`): the camel's and the armadillo's 90-degree limb edits decode with no flipped
// triangle (eq. 6.3's G decoder flips 3 on the camel, 2026-12-16, and G's own minimum flips 5:
// see real_mesh_test.cpp), with G and the Laplacian's G printed beside them; a rigid motion of
// the camel is reproduced exactly from the first frame.
#include <gtest/gtest.h>

#include <random>

#include "meshio/mesh_io.h"
#include "solver/decoder.h"
#include "solver/laplacian_baseline.h"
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

DecoderSettings arap_settings() {
  DecoderSettings s;
  s.energy = ShapeEnergy::kArap;
  s.full_energy = true;
  s.threads = 2;
  return s;
}

void check_edit(const std::string& rel) {
  Mesh mesh;
  const auto rig = bake_file(rel, 16, mesh);
  const auto targets = test::rotate_limb(mesh, rig->marker_vertices(), 0.4);
  Decoder dec(rig, arap_settings());
  const FrameReport& r = dec.decode(targets);
  ASSERT_FALSE(r.fell_back) << r.reason;
  const double g_lap = dec.full_energy(laplacian_deform(*rig, targets));
  const std::size_t folds = test::count_folds(mesh.positions, dec.positions(), mesh.triangles);
  std::cout << "[ " << rel << " " << mesh.vertex_count() << " V, 16 markers, limb 90 deg, ARAP ] G = " << r.energy
            << ", Laplacian G = " << g_lap << ", flipped " << folds << " (" << r.ms_total << " ms, " << r.iterations
            << " + " << r.full_iterations << " iterations)\n";
  EXPECT_EQ(folds, 0u);
  EXPECT_LE(r.energy, 1e-3);
  for (std::size_t k = 0; k < targets.size(); ++k)
    EXPECT_LT((dec.positions()[rig->marker_vertices()[k]] - targets[k]).norm(), 1e-5 * rig->diagonal);
  ::testing::Test::RecordProperty("mean_value_G", std::to_string(r.energy));
  ::testing::Test::RecordProperty("laplacian_G", std::to_string(g_lap));
  ::testing::Test::RecordProperty("flipped_triangles", std::to_string(folds));
}

TEST(ArapDecodeReal, LargeEditCamelFlipsNothing) {
  BONELESS_REQUIRE_DATA("meshes/cgal/camel.off");
  check_edit("meshes/cgal/camel.off");
}

TEST(ArapDecodeReal, LargeEditArmadilloFlipsNothing) {
  BONELESS_REQUIRE_DATA("meshes/cgal/armadillo.off");
  check_edit("meshes/cgal/armadillo.off");
}

TEST(ArapDecodeReal, RigidMotionOfTheCamelIsExact) {
  BONELESS_REQUIRE_DATA("meshes/cgal/camel.off");
  Mesh mesh;
  const auto rig = bake_file("meshes/cgal/camel.off", 16, mesh);
  Decoder dec(rig, arap_settings());
  std::mt19937 rng(17);
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::Isometry3d m = test::random_rigid(rng, rig->diagonal);
    std::vector<Vec3f> targets;
    for (std::uint32_t v : rig->marker_vertices()) targets.push_back((m * mesh.positions[v].cast<double>()).cast<float>());
    ASSERT_FALSE(dec.decode(targets).fell_back);
    double worst = 0.0;
    for (std::size_t i = 0; i < mesh.vertex_count(); ++i)
      worst = std::max(worst, (dec.positions()[i].cast<double>() - m * mesh.positions[i].cast<double>()).norm());
    EXPECT_LT(worst / rig->diagonal, 1e-6) << "trial " << trial;
  }
}

}  // namespace
}  // namespace boneless::solver
