// The skinning evaluator on the real sample characters (label `real`): every vertex recomputed
// with an independent implementation written here (hand-composed TRS chains along the parent
// chain, hand-written quaternion matrix and slerp, joint matrix = world(joint) * inverseBind,
// weights normalised), at times before, inside and after the animation.
#include <gtest/gtest.h>

#include <cmath>

#include "meshio/gltf_io.h"
#include "eval/gltf_skinning.h"
#include "support/test_data.h"

namespace boneless::eval {
namespace {

// Quaternion (x, y, z, w) to rotation matrix, written out.
Mat3d quat_to_matrix(double x, double y, double z, double w) {
  const double n = std::sqrt(x * x + y * y + z * z + w * w);
  x /= n, y /= n, z /= n, w /= n;
  Mat3d m;
  m << 1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),  //
      2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),  //
      2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y);
  return m;
}

// Slerp by the formula (shortest path), x, y, z, w order.
std::array<double, 4> hand_slerp(std::array<double, 4> a, std::array<double, 4> b, double u) {
  double d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
  if (d < 0) {
    for (double& x : b) x = -x;
    d = -d;
  }
  std::array<double, 4> r;
  if (d > 0.9999) {
    for (int i = 0; i < 4; ++i) r[i] = a[i] + u * (b[i] - a[i]);
  } else {
    const double th = std::acos(d);
    const double sa = std::sin((1 - u) * th) / std::sin(th), sb = std::sin(u * th) / std::sin(th);
    for (int i = 0; i < 4; ++i) r[i] = sa * a[i] + sb * b[i];
  }
  return r;
}

// Expected vertex positions at time t (LINEAR samplers only, as in the sample files).
std::vector<Vec3d> recompute(const GltfAsset& a, int anim, double t) {
  struct T {
    Vec3d tr;
    std::array<double, 4> q;
    Vec3d sc;
    bool matrix;
  };
  std::vector<T> trs(a.nodes.size());
  for (std::size_t n = 0; n < a.nodes.size(); ++n)
    trs[n] = {a.nodes[n].translation,
              {a.nodes[n].rotation[0], a.nodes[n].rotation[1], a.nodes[n].rotation[2], a.nodes[n].rotation[3]},
              a.nodes[n].scale,
              a.nodes[n].has_matrix};
  if (anim >= 0) {
    for (const GltfChannel& ch : a.animations[std::size_t(anim)].channels) {
      const GltfSampler& s = a.animations[std::size_t(anim)].samplers[std::size_t(ch.sampler)];
      EXPECT_EQ(s.interpolation, GltfInterpolation::kLinear);
      const int c = s.components;
      std::size_t k = 0;  // linear search for the interval
      while (k + 1 < s.input.size() && s.input[k + 1] <= t) ++k;
      const std::size_t k1 = std::min(k + 1, s.input.size() - 1);
      double u = 0;
      if (t > s.input[k] && k1 != k) u = (t - s.input[k]) / (s.input[k1] - s.input[k]);
      if (t <= s.input.front()) k = 0, u = 0;
      auto val = [&](std::size_t key, int i) { return double(s.output[key * std::size_t(c) + std::size_t(i)]); };
      T& x = trs[std::size_t(ch.node)];
      if (ch.path == GltfPath::kRotation) {
        x.q = hand_slerp({val(k, 0), val(k, 1), val(k, 2), val(k, 3)}, {val(k1, 0), val(k1, 1), val(k1, 2), val(k1, 3)},
                         u);
      } else if (ch.path == GltfPath::kTranslation || ch.path == GltfPath::kScale) {
        Vec3d v;
        for (int i = 0; i < 3; ++i) v[i] = val(k, i) + u * (val(k1, i) - val(k, i));
        (ch.path == GltfPath::kTranslation ? x.tr : x.sc) = v;
      }
    }
  }
  auto local = [&](std::size_t n) {
    if (trs[n].matrix) return Mat4d(a.nodes[n].matrix);
    Mat4d m = Mat4d::Identity();
    m.block<3, 3>(0, 0) = quat_to_matrix(trs[n].q[0], trs[n].q[1], trs[n].q[2], trs[n].q[3]) * trs[n].sc.asDiagonal();
    m.block<3, 1>(0, 3) = trs[n].tr;
    return m;
  };
  auto world = [&](int n) {
    Mat4d m = local(std::size_t(n));
    for (int p = a.nodes[std::size_t(n)].parent; p >= 0; p = a.nodes[std::size_t(p)].parent) m = local(std::size_t(p)) * m;
    return m;
  };
  const GltfSkin& skin = a.skins[std::size_t(a.nodes[std::size_t(a.mesh_node)].skin)];
  std::vector<Mat4d> jm;
  for (std::size_t j = 0; j < skin.joints.size(); ++j) jm.push_back(world(skin.joints[j]) * skin.inverse_bind_matrices[j]);
  std::vector<Vec3d> out;
  for (std::size_t v = 0; v < a.mesh.vertex_count(); ++v) {
    const auto& w = a.weights[v];
    const double sum = double(w[0]) + w[1] + w[2] + w[3];
    Mat4d m = Mat4d::Zero();
    for (int k = 0; k < 4; ++k) m += (double(w[k]) / sum) * jm[a.joints[v][k]];
    out.push_back((m * a.mesh.positions[v].cast<double>().homogeneous()).head<3>());
  }
  return out;
}

class RealCharacters : public ::testing::TestWithParam<const char*> {};

TEST_P(RealCharacters, MatchesIndependentRecomputation) {
  const std::string rel = std::string("gltf/") + GetParam();
  BONELESS_REQUIRE_DATA(rel);
  const GltfAsset a = read_gltf(test::data_file(rel));
  SkinnedCharacter ch(a, rel);
  const double diag = bounding_box(a.mesh.positions).diagonal();
  // Rest: the skinned mesh equals the mesh as placed in the scene (mesh node world * positions)
  // for these files, whose node rest transforms are the bind pose.
  const Mat4d nw = a.world_matrix(a.mesh_node);
  auto rest = ch.pose(-1, 0);
  for (std::size_t v = 0; v < rest.size(); ++v)
    ASSERT_LT((rest[v].cast<double>() - (nw * a.mesh.positions[v].cast<double>().homogeneous()).head<3>()).norm(),
              1e-5 * diag)
        << v;
  auto [t0, t1] = ch.time_range(0);
  ASSERT_GT(t1, t0);
  for (double t : {t0 - 1.0, t0, t0 + 0.37 * (t1 - t0), t0 + 0.81 * (t1 - t0), t1, t1 + 2.0}) {
    auto got = ch.pose(0, t);
    auto want = recompute(a, 0, t);
    double worst = 0;
    for (std::size_t v = 0; v < got.size(); ++v) worst = std::max(worst, (got[v].cast<double>() - want[v]).norm());
    EXPECT_LT(worst, 1e-5 * diag) << GetParam() << " t=" << t;
  }
  // The animation moves the character (the test would pass trivially otherwise).
  auto mid = ch.pose(0, 0.5 * (t0 + t1));
  double moved = 0;
  for (std::size_t v = 0; v < mid.size(); ++v) moved = std::max(moved, double((mid[v] - rest[v]).norm()));
  EXPECT_GT(moved, 0.01 * diag);
}

INSTANTIATE_TEST_SUITE_P(Gltf, RealCharacters, ::testing::Values("CesiumMan.glb", "Fox.glb", "RiggedSimple.glb"));

TEST(RealCharacters, CesiumManWeightsAreNormalised) {
  BONELESS_REQUIRE_DATA("gltf/CesiumMan.glb");
  const GltfAsset a = read_gltf(test::data_file("gltf/CesiumMan.glb"));
  double worst_file = 0;
  for (const auto& w : a.weights) worst_file = std::max(worst_file, std::abs(double(w[0]) + w[1] + w[2] + w[3] - 1));
  EXPECT_GT(worst_file, 1e-3);  // the file's sums are off one: normalisation matters here
  SkinnedCharacter ch(a);
  for (const auto& w : ch.weights()) ASSERT_NEAR(double(w[0]) + w[1] + w[2] + w[3], 1.0, 1e-5);
}

}  // namespace
}  // namespace boneless::eval
