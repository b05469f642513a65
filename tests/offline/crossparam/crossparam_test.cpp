// The chapter-3 pipeline on two deformed icospheres: the layout is a triangulation of the
// features, no triangle flips, features land on features, a_to_b then b_to_a returns the
// vertices, and the compatible meshes share one connectivity and stay near their surfaces.
#include <gtest/gtest.h>

#include <map>

#include "offline/crossparam/crossparam.h"
#include "offline/crossparam/mesh_distance.h"
#include "offline/crossparam/remesh.h"
#include "tests/offline/crossparam/test_meshes.h"

namespace boneless::crossparam {
namespace {

class CrossparamTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    a_ = new Mesh(test::deformed_sphere_a());
    b_ = new Mesh(test::deformed_sphere_b());
    pairs_ = test::icosahedron_pairs();
    result_ = new Result(cross_parameterize(*a_, *b_, pairs_, {}, {"a", "b"}));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete a_;
    delete b_;
  }
  static Mesh* a_;
  static Mesh* b_;
  static std::vector<FeaturePair> pairs_;
  static Result* result_;
};
Mesh* CrossparamTest::a_ = nullptr;
Mesh* CrossparamTest::b_ = nullptr;
std::vector<FeaturePair> CrossparamTest::pairs_;
Result* CrossparamTest::result_ = nullptr;

TEST_F(CrossparamTest, BaseDomainIsATriangulationOfTheFeatures) {
  const auto& tris = result_->base_triangles;
  ASSERT_EQ(tris.size(), 2 * pairs_.size() - 4);
  EXPECT_EQ(result_->report.paths, 3 * pairs_.size() - 6);
  // Closed and consistently oriented: every directed edge once, its reverse once.
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (const auto& t : tris)
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  for (const auto& [e, count] : directed) {
    EXPECT_EQ(count, 1);
    EXPECT_EQ(directed.count({e.second, e.first}), 1u);
  }
}

TEST_F(CrossparamTest, NoTriangleFlipsOrDegenerates) {
  for (int s = 0; s < 2; ++s) {
    EXPECT_EQ(result_->report.initial[s].flipped, 0u);
    EXPECT_EQ(result_->report.smoothed[s].flipped, 0u);
    EXPECT_EQ(result_->report.smoothed[s].degenerate, 0u);
    EXPECT_GE(result_->report.smoothed[s].distortion_mean, 1.0);
  }
}

TEST_F(CrossparamTest, FeaturesLandOnTheirFeatures) {
  for (const FeaturePair& p : pairs_) {
    EXPECT_LT((evaluate(*b_, result_->a_to_b[p.a]) - b_->positions[p.b]).norm(), 1e-5f);
    EXPECT_LT((evaluate(*a_, result_->b_to_a[p.b]) - a_->positions[p.a]).norm(), 1e-5f);
  }
}

// a_to_b then b_to_a (interpolated over B's triangle) returns each vertex of A, and the other way.
TEST_F(CrossparamTest, RoundTripReturnsTheVertices) {
  const Mesh* mesh[2] = {a_, b_};
  const std::vector<SurfacePoint>* there[2] = {&result_->a_to_b, &result_->b_to_a};
  for (int s = 0; s < 2; ++s) {
    const Mesh& m = *mesh[s];
    const Mesh& other = *mesh[1 - s];
    const float diag = bounding_box(m.positions).diagonal();
    std::size_t close = 0;
    for (std::size_t v = 0; v < m.vertex_count(); ++v) {
      const SurfacePoint& p = (*there[s])[v];
      ASSERT_LT(p.triangle, other.triangle_count());
      EXPECT_NEAR(p.w[0] + p.w[1] + p.w[2], 1.0f, 1e-5f);
      const Tri& t = other.triangles[p.triangle];
      Vec3f q = Vec3f::Zero();
      for (int i = 0; i < 3; ++i) q += p.w[i] * evaluate(m, (*there[1 - s])[t[i]]);
      if ((q - m.positions[v]).norm() < 0.01f * diag) ++close;
    }
    EXPECT_GE(double(close), 0.99 * double(m.vertex_count())) << "mesh " << s;
  }
}

// The map is onto at the level of patches: the images of A's vertices reach every patch of B.
TEST_F(CrossparamTest, EveryPatchOfBIsHit) {
  std::vector<int> hits(result_->base_triangles.size(), 0);
  for (const SurfacePoint& p : result_->a_to_b) ++hits[result_->b_patch[p.triangle]];
  for (std::size_t t = 0; t < hits.size(); ++t) EXPECT_GT(hits[t], 0) << "patch " << t;
}

TEST_F(CrossparamTest, CompatibleMeshesShareConnectivityAndApproximateBoth) {
  const Mesh& ca = result_->a_compatible;
  const Mesh& cb = result_->b_compatible;
  ASSERT_EQ(ca.triangles, cb.triangles);
  ASSERT_EQ(ca.vertex_count(), cb.vertex_count());
  ASSERT_GE(ca.vertex_count(), a_->vertex_count());
  const double da = bounding_box(a_->positions).diagonal(), db = bounding_box(b_->positions).diagonal();
  EXPECT_LT(hausdorff(ca, *a_) / da, 0.005);
  EXPECT_LT(hausdorff(cb, *b_) / db, 0.005);
  EXPECT_GE(min_angle_degrees(ca.positions, ca.triangles), 1.0);
  EXPECT_GE(min_angle_degrees(cb.positions, cb.triangles), 1.0);
}

TEST_F(CrossparamTest, ReportNamesEveryStage) {
  const std::string json = report_json(result_->report);
  for (const char* key : {"layout", "parameterization", "smoothing", "maps", "remeshing", "flipped_triangles",
                          "distortion_mean", "patches"})
    EXPECT_NE(json.find(key), std::string::npos) << key;
}

// The smoothing across patch boundaries (off by default) moves vertices between patches and
// never flips a triangle; features stay where they are.
TEST(CrossparamSmoothing, MovesVerticesWithoutFlips) {
  const Mesh a = test::deformed_sphere_a(), b = test::deformed_sphere_b();
  const auto pairs = test::icosahedron_pairs();
  Options o;
  o.remesh = false;
  o.smoothing_sweeps = 60;
  const Result r = cross_parameterize(a, b, pairs, o, {"a", "b"});
  for (int s = 0; s < 2; ++s) {
    EXPECT_GT(r.report.smoothing_moves[s], 0u);
    EXPECT_EQ(r.report.smoothed[s].flipped, 0u);
  }
  for (const FeaturePair& p : pairs) EXPECT_LT((evaluate(b, r.a_to_b[p.a]) - b.positions[p.b]).norm(), 1e-5f);
  const float diag = bounding_box(a.positions).diagonal();
  std::size_t close = 0;
  for (std::size_t v = 0; v < a.vertex_count(); ++v) {
    const Tri& t = b.triangles[r.a_to_b[v].triangle];
    Vec3f q = Vec3f::Zero();
    for (int i = 0; i < 3; ++i) q += r.a_to_b[v].w[i] * evaluate(a, r.b_to_a[t[i]]);
    if ((q - a.positions[v]).norm() < 0.01f * diag) ++close;
  }
  EXPECT_GE(double(close), 0.99 * double(a.vertex_count()));
}

// With four features the base domain is a tetrahedron (the smallest legal layout).
TEST(CrossparamSmall, FourFeaturesGiveATetrahedron) {
  const Mesh a = test::deformed_sphere_a(), b = test::deformed_sphere_b();
  const std::vector<FeaturePair> pairs{{0, 0}, {3, 3}, {5, 5}, {10, 10}};
  Options o;
  o.remesh = false;
  const Result r = cross_parameterize(a, b, pairs, o, {"a", "b"});
  EXPECT_EQ(r.base_triangles.size(), 4u);
  EXPECT_EQ(r.report.smoothed[0].flipped + r.report.smoothed[1].flipped, 0u);
  for (const FeaturePair& p : pairs) EXPECT_LT((evaluate(b, r.a_to_b[p.a]) - b.positions[p.b]).norm(), 1e-5f);
}

}  // namespace
}  // namespace boneless::crossparam
