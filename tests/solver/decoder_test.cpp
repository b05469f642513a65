// Decoder on generated meshes: rigid motions reproduce the moved mesh, invalid markers are
// solved free, failures keep the last good pose, threads do not change the result, and the
// walk cycle decodes with a small G and no folds.
#include "solver/decoder.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "solver/humanoid_scene.h"
#include "solver/laplacian_baseline.h"
#include "solver/solver_test_util.h"
#include "support/fold_judge.h"
#include "support/shape_change.h"

namespace boneless::solver {
namespace {

std::shared_ptr<const Rig> bake(const Mesh& mesh, const std::vector<MarkerBinding>& markers, double opt = 0.03) {
  BakeOptions o;
  o.opt_fraction = opt;
  o.threads = 2;
  return std::make_shared<const Rig>(bake_rig(mesh, markers, o));
}

// Max vertex error of decoding a rigid motion of the rest marker positions, over `trials`
// random motions, relative to the bounding-box diagonal.
double rigid_error(const std::shared_ptr<const Rig>& rig, int trials, unsigned threads) {
  std::mt19937 rng(5);
  DecoderSettings s;
  s.threads = threads;
  Decoder dec(rig, s);
  double worst = 0.0;
  for (int t = 0; t < trials; ++t) {
    const Eigen::Isometry3d m = test::random_rigid(rng, rig->diagonal);
    std::vector<Vec3f> targets;
    for (std::uint32_t v : rig->marker_vertices()) targets.push_back((m * rig->mesh.positions[v].cast<double>()).cast<float>());
    const FrameReport& r = dec.decode(targets);
    EXPECT_FALSE(r.fell_back) << r.reason;
    const auto out = dec.positions();
    for (std::size_t i = 0; i < out.size(); ++i)
      worst = std::max(worst, (out[i].cast<double>() - m * rig->mesh.positions[i].cast<double>()).norm());
  }
  return worst / rig->diagonal;
}

TEST(Decoder, RigidMotionReproducesTheMovedMeshClosed) {
  const auto scene = test::make_humanoid_scene(5000);
  const auto rig = bake(scene.mesh, scene.markers);
  EXPECT_GT(rig->hierarchy.levels.size(), 5u);
  EXPECT_LT(rig->hierarchy.opt.size(), scene.mesh.vertex_count() / 10);
  EXPECT_LT(rigid_error(rig, 4, 1), 1e-6);
}

TEST(Decoder, RigidMotionReproducesTheMovedMeshOpen) {
  const Mesh cap = test::open_cap(4);
  const auto rig = bake(cap, test::bindings(test::farthest_points(cap, 12)));
  std::size_t boundary_encodings = 0;
  for (const auto& level : rig->hierarchy.levels)
    for (EncodingKind k : level.kinds) boundary_encodings += k == EncodingKind::kBoundary;
  EXPECT_GT(boundary_encodings, 10u) << "boundary vertices should be removed through the boundary variant";
  EXPECT_LT(rigid_error(rig, 4, 2), 1e-6);
}

TEST(Decoder, ThreadCountDoesNotChangeTheResult) {
  // 12K vertices: an optimisation level above GaussNewtonSolver::kDissectMin, so the two-thread
  // triangular solves split over the dissected factor.
  for (std::size_t vertices : {5000u, 12000u}) {
    const auto scene = test::make_humanoid_scene(vertices);
    const auto rig = bake(scene.mesh, scene.markers);
    DecoderSettings one, two;
    two.threads = 2;
    Decoder a(rig, one), b(rig, two);
    for (double t : {0.1, 0.3}) {
      const auto targets = scene.targets(t);
      a.decode(targets);
      b.decode(targets);
      ASSERT_EQ(a.positions().size(), b.positions().size());
      for (std::size_t i = 0; i < a.positions().size(); ++i)
        ASSERT_EQ(a.positions()[i], b.positions()[i]) << vertices << " vertices, vertex " << i;
    }
  }
}

// The walk's worst G over 10 frames (printed): 3.6e-5 with issue 15's decoder in progress
// (2026-12-21); bounded at 2x 1e-4 to leave 3ab2a9d's decoder room (the bound was 1e-3, which the
// Laplacian baseline meets too).
constexpr double kWalkWorstG = 1e-4;

TEST(Decoder, WalkCycleHasSmallEnergyAndNoFolds) {
  const auto scene = test::make_humanoid_scene(8000);
  const auto rig = bake(scene.mesh, scene.markers);
  DecoderSettings s;
  s.full_energy = true;
  Decoder dec(rig, s);
  double worst_g = 0.0;
  for (int f = 0; f < 10; ++f) {
    const auto targets = scene.targets(0.11 * f);
    const FrameReport& r = dec.decode(targets);
    ASSERT_FALSE(r.fell_back) << r.reason;
    worst_g = std::max(worst_g, r.energy);
    EXPECT_LE(r.energy, 2.0 * kWalkWorstG) << "frame " << f;
    EXPECT_LE(r.energy_opt, r.energy_opt_initial);
    EXPECT_EQ(test::count_inverted(scene.mesh.positions, dec.positions(), scene.mesh.triangles), 0u) << "frame " << f;
    for (std::size_t k = 0; k < targets.size(); ++k)
      EXPECT_EQ(dec.positions()[scene.markers[k].file_vertex], targets[k]) << "markers sit on their targets";
  }
  std::cout << "[ humanoid 8K walk, 10 frames ] worst G " << worst_g << "\n";
}

constexpr double kFreeMarkerWorst = 0.005;  // of the diagonal; the bound is twice this

TEST(Decoder, InvalidAndNonFiniteMarkersAreSolvedFree) {
  const auto scene = test::make_humanoid_scene(5000);
  const auto rig = bake(scene.mesh, scene.markers);
  DecoderSettings s;
  s.full_energy = true;
  Decoder dec(rig, s);
  auto targets = scene.targets(0.4);
  const FrameReport full = dec.decode(targets);
  const double g_full = full.energy;
  dec.reset();
  std::vector<std::uint8_t> valid(targets.size(), 1);
  for (std::size_t k = 0; k < targets.size(); k += 5) valid[k] = 0;  // 20 % flagged invalid
  targets[1] = Vec3f(NAN, 0, 0);
  targets[2] = Vec3f(INFINITY, 1, 1);
  const FrameReport& r = dec.decode(targets, valid);
  EXPECT_FALSE(r.fell_back) << r.reason;
  EXPECT_EQ(r.markers_free, 10u);
  EXPECT_EQ(r.markers_fixed, 30u);
  for (const Vec3f& p : dec.positions()) ASSERT_TRUE(p.allFinite());
  // A free marker lands near where its joint carries it: 0.14 % of the diagonal at worst with issue
  // 15's decoder in progress (2026-12-21, printed); bounded at 1 % (it was 10 %).
  const auto truth = scene.targets(0.4);
  double worst = 0.0;
  for (std::size_t k : {0u, 1u, 2u, 5u}) {
    const double err = (dec.positions()[scene.markers[k].file_vertex] - truth[k]).norm() / rig->diagonal;
    worst = std::max(worst, err);
    EXPECT_LT(err, 2.0 * kFreeMarkerWorst) << scene.markers[k].name;
  }
  std::cout << "[ humanoid 5K, 20 % markers free ] worst free-marker distance " << worst << " of the diagonal\n";
  EXPECT_LT(r.energy, 10.0 * g_full + 1e-4);
}

TEST(Decoder, FailuresKeepTheLastGoodPose) {
  const auto scene = test::make_humanoid_scene(5000);
  const auto rig = bake(scene.mesh, scene.markers);
  Decoder dec(rig);
  dec.decode(scene.targets(0.2));
  const std::vector<Vec3f> good(dec.positions().begin(), dec.positions().end());
  std::vector<Vec3f> nan_targets(scene.markers.size(), Vec3f(NAN, NAN, NAN));
  const FrameReport& r1 = dec.decode(nan_targets);
  EXPECT_TRUE(r1.fell_back);
  EXPECT_FALSE(r1.reason.empty());
  EXPECT_TRUE(std::equal(good.begin(), good.end(), dec.positions().begin()));
  const std::vector<Vec3f> too_few(3, Vec3f::Zero());
  EXPECT_TRUE(dec.decode(too_few).fell_back);
  EXPECT_TRUE(std::equal(good.begin(), good.end(), dec.positions().begin()));
  // Absurdly far targets: either solved or refused, never NaN.
  std::vector<Vec3f> far = scene.targets(0.2);
  far[3] = Vec3f(1e30f, 0, 0);
  dec.decode(far);
  for (const Vec3f& p : dec.positions()) ASSERT_TRUE(p.allFinite());
}

TEST(Decoder, BeatsTheLaplacianBaselineOnALargeRotation) {
  const auto scene = test::make_humanoid_scene(5000);
  std::vector<std::uint32_t> ids;
  for (const auto& m : scene.markers) ids.push_back(m.file_vertex);
  const auto rig = bake(scene.mesh, scene.markers);
  const auto targets = test::rotate_limb(scene.mesh, ids, 0.45);
  DecoderSettings s;
  s.full_energy = true;
  Decoder dec(rig, s);
  const FrameReport& r = dec.decode(targets);
  ASSERT_FALSE(r.fell_back);
  // "Better" by neutral shape metrics (edge-length and dihedral change against the rest mesh),
  // not by G, which is the decoder's own objective.
  const std::vector<Vec3d> lap = laplacian_deform(*rig, targets);
  const double g_lap = dec.full_energy(lap);
  std::vector<Vec3f> lap_file(scene.mesh.vertex_count());
  for (std::size_t i = 0; i < lap_file.size(); ++i) lap_file[i] = lap[rig->file_to_welded[i]].cast<float>();
  const test::ShapeChangeMeter meter(scene.mesh.positions, scene.mesh.triangles);
  const test::ShapeChange ours = meter.measure(dec.positions()), other = meter.measure(lap_file);
  std::cout << "[ humanoid 5K limb 90 deg ] mean-value G = " << r.energy << ", Laplacian G = " << g_lap
            << "; edge change " << ours.edge << " (Laplacian " << other.edge << "), dihedral change " << ours.dihedral
            << " (Laplacian " << other.dihedral << ")\n";
  EXPECT_LT(ours.edge, other.edge);
  EXPECT_LT(ours.dihedral, other.dihedral);
  EXPECT_LT(r.energy, g_lap);
}

// Eq. 6.3 sums over every vertex, held markers included, and the fine sweeps cannot see a held
// marker's own term: without moving it onto the marker's neighbourhood, the neighbourhood drifts
// off the marker: on this walk frame the markers' own terms then hold 40 % of G (3.4e-5 of
// 8.5e-5; two thirds on the camel's limb edit).
TEST(Decoder, HeldMarkersStayInsideTheirRings) {
  const auto scene = test::make_humanoid_scene(5000);
  const auto rig = bake(scene.mesh, scene.markers);
  DecoderSettings s;
  s.full_energy = true;
  s.energy = ShapeEnergy::kMeanValue;  // the G sweeps' marker attachment (the ARAP decode does not minimise G)
  Decoder dec(rig, s);
  const FrameReport& r = dec.decode(scene.targets(0.7));
  ASSERT_FALSE(r.fell_back);
  const EncodedSet full = encode_mesh(rig->welded_positions, rig->welded_triangles);
  const auto x = dec.welded_positions();
  double markers_g = 0.0;
  for (std::uint32_t m : rig->hierarchy.markers) {
    ASSERT_NE(full.kinds[m], EncodingKind::kNone);
    const std::uint32_t o = full.offsets[m];
    const Vec3d f = decode_vertex_indexed(full.kinds[m], full.weights.data() + o, full.coef[m], full.ring.data() + o,
                                          full.valence(m), x.data());
    markers_g += 0.5 * (x[m] - f).squaredNorm();
  }
  markers_g /= rig->diagonal * rig->diagonal;
  std::cout << "[ humanoid 5K walk t=0.7 ] G = " << r.energy << ", of which markers' own terms " << markers_g << "\n";
  EXPECT_GT(r.energy, 0.0);
  EXPECT_LT(markers_g, 0.01 * r.energy);
}

// A marker past the mesh's vertices is an InputError that counts as `inspect` and the marker map
// do: the file's positions are its vertices; corners split where UVs or normals differ are render
// vertices (ids past the positions name those).
TEST(BakeRig, AMarkerPastTheVerticesCountsTheFilesPositions) {
  Mesh tet;
  const Vec3f p[4] = {Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(0, 1, 0), Vec3f(0, 0, 1)};
  const Tri faces[4] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  for (const Tri& f : faces) {  // every face its own three corners: 12 render vertices, 4 positions
    const auto base = std::uint32_t(tet.positions.size());
    for (std::uint32_t c : f) tet.positions.push_back(p[c]);
    tet.triangles.push_back({base, base + 1, base + 2});
  }
  auto message = [](const Mesh& mesh, std::uint32_t vertex) {
    try {
      bake_rig(mesh, std::vector<MarkerBinding>{{"m", vertex}}, {}, "tet.obj");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string split = message(tet, 12);
  EXPECT_NE(split.find("marker 'm' uses vertex 12 but the mesh has 4 vertices (ids up to 11 name its 12 render vertices"),
            std::string::npos)
      << split;
  Mesh plain;
  plain.positions.assign(p, p + 4);
  plain.triangles.assign(faces, faces + 4);
  const std::string whole = message(plain, 4);
  EXPECT_NE(whole.find("marker 'm' uses vertex 4 but the mesh has 4 vertices"), std::string::npos) << whole;
  EXPECT_EQ(whole.find("render"), std::string::npos) << whole;
}

}  // namespace
}  // namespace boneless::solver
