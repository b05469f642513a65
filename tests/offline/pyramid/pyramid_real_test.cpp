// Pyramid coordinates on the shared data (label `real`): pose reconstruction on the Sumner cat
// (16 handles from the marker suggester on the reference, moved to the true pose) against the
// linear Laplacian baseline, and the low-poly cat run's morph (quads and triangles, boundary
// and non-manifold edges) against linear interpolation. Prints the figures; the full table
// (both animals, 10 and 16 handles, mean-value and ARAP too) is benchmarks/pyramid_pose_table.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>

#include "core/mesh.h"
#include "solver/laplacian_baseline.h"
#include "meshio/mesh_io.h"
#include "offline/markers/marker_suggest.h"
#include "offline/pyramid/pyramid_morph.h"
#include "offline/pyramid/pyramid_solve.h"
#include "solver/rig.h"
#include "support/test_data.h"

namespace boneless {
namespace {

std::vector<Vec3d> welded_of(const Mesh& m, const WeldMap& map) {
  std::vector<Vec3d> out(map.welded_count());
  for (std::size_t w = 0; w < out.size(); ++w) out[w] = m.positions[map.welded_to_file[w]].cast<double>();
  return out;
}

double mean_error_pct(std::span<const Vec3d> x, std::span<const Vec3d> truth, double diag) {
  double s = 0;
  for (std::size_t i = 0; i < x.size(); ++i) s += (x[i] - truth[i]).norm();
  return 100.0 * s / double(x.size()) / diag;
}

TEST(PyramidReal, SumnerCatPosesBeatTheLaplacianBaselineWith16Handles) {
  BONELESS_REQUIRE_DATA("poses/sumner/cat-poses");
  const auto dir = test::data_file("poses/sumner/cat-poses");
  const Mesh ref = read_mesh(dir / "cat-reference.obj");
  const WeldedMesh welded = weld(ref);
  const std::vector<Vec3d> rest = welded_of(ref, welded.map);
  const double diag = bounding_box(welded.positions).diagonal();
  markers::SuggestOptions options;
  options.count = 16;
  const auto handles = markers::suggest_marker_vertices(welded.positions, welded.triangles, options);
  std::vector<MarkerBinding> bindings;
  for (std::size_t k = 0; k < handles.size(); ++k)
    bindings.push_back({"H" + std::to_string(k), welded.map.welded_to_file[handles[k]]});
  solver::BakeOptions bake;
  bake.threads = 1;
  const solver::Rig rig = solver::bake_rig(ref, bindings, bake);
  pyramid::Solver pyr(rest, welded.triangles, handles);
  double sum_p = 0, sum_l = 0;
  int poses = 0;
  for (int p = 1; p <= 9; p += 2) {  // five of the nine poses keep the test short
    char name[32];
    std::snprintf(name, sizeof name, "cat-%02d.obj", p);
    const std::vector<Vec3d> truth = welded_of(read_mesh(dir / name), welded.map);
    std::vector<Vec3d> targets;
    std::vector<Vec3f> targets_f;
    for (std::uint32_t h : handles) {
      targets.push_back(truth[h]);
      targets_f.push_back(truth[h].cast<float>());
    }
    pyramid::SolveReport report;
    const std::vector<Vec3d> xp = pyr.solve(targets, {}, {}, &report);
    const std::vector<Vec3d> lap_rig = solver::laplacian_deform(rig, targets_f);
    std::vector<Vec3d> xl(rest.size());
    for (std::size_t w = 0; w < rest.size(); ++w) xl[w] = lap_rig[rig.file_to_welded[welded.map.welded_to_file[w]]];
    const double ep = mean_error_pct(xp, truth, diag), el = mean_error_pct(xl, truth, diag);
    std::printf("%s: pyramid %.3f %%, Laplacian %.3f %% of the diagonal (%d rounds)\n", name, ep, el, report.iterations);
    // Per pose: never far above the baseline (measured: at most 1.2 % above it, on cat-06 / cat-08
    // with 16 handles; see BENCHMARKS.md); the handles are met exactly.
    EXPECT_LT(ep, 1.05 * el) << name;
    for (std::size_t k = 0; k < handles.size(); ++k) EXPECT_EQ(xp[handles[k]], targets[k]);
    sum_p += ep;
    sum_l += el;
    ++poses;
  }
  EXPECT_LT(sum_p / poses, 0.95 * sum_l / poses);
}

TEST(PyramidReal, LowPolyCatRunMorphsThroughItsNonManifoldEdges) {
  BONELESS_REQUIRE_DATA("poses/lowpoly-cat-run/cat_000019.obj");
  const auto dir = test::data_file("poses/lowpoly-cat-run");
  const Mesh first = read_mesh(dir / "cat_000001.obj");
  const WeldedMesh welded = weld(first);
  const std::vector<Vec3d> a = welded_of(first, welded.map);
  const std::vector<Vec3d> b = welded_of(read_mesh(dir / "cat_000019.obj"), welded.map);
  pyramid::MorphOptions options;
  options.frames = 19;
  std::vector<pyramid::MorphFrameReport> report;
  const auto frames = pyramid::morph(a, b, welded.triangles, options, &report);
  const auto linear = pyramid::linear_morph(a, b, 19);
  ASSERT_EQ(frames.size(), 19u);
  EXPECT_EQ(frames.front(), a);
  EXPECT_EQ(frames.back(), b);
  const double diag = bounding_box(welded.positions).diagonal();
  const double ends = 0.5 * (pyramid::signed_volume(a, welded.triangles) + pyramid::signed_volume(b, welded.triangles));
  for (int k = 2; k <= 18; ++k) {
    const std::vector<Vec3d> truth = welded_of(read_mesh(dir / ("cat_0000" + std::string(k < 10 ? "0" : "") +
                                                                 std::to_string(k) + ".obj")),
                                               welded.map);
    const auto& f = frames[std::size_t(k - 1)];
    for (const Vec3d& p : f) ASSERT_TRUE(p.allFinite()) << "frame " << k;
    std::printf("frame %d: pyramid %.3f %%, linear %.3f %%; volume pyramid %+.1f %%, linear %+.1f %%, true %+.1f %%\n",
                k, mean_error_pct(f, truth, diag), mean_error_pct(linear[std::size_t(k - 1)], truth, diag),
                100 * (pyramid::signed_volume(f, welded.triangles) / ends - 1),
                100 * (pyramid::signed_volume(linear[std::size_t(k - 1)], welded.triangles) / ends - 1),
                100 * (pyramid::signed_volume(truth, welded.triangles) / ends - 1));
    // Each in-between is a reconstruction of the interpolated coordinates: its residual is far
    // below the distance the coordinates travel (measured under 0.01 of the diagonal).
    EXPECT_LT(report[std::size_t(k - 1)].residual, 0.02) << "frame " << k;
  }
}

}  // namespace
}  // namespace boneless
