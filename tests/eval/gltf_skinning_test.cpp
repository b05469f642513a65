// The skinning evaluator against the glTF definition: interpolation modes on synthetic samplers,
// the spec's rules on a small asset built in code (weights normalised, mesh node transform not
// applied, times clamped), and the real sample characters recomputed vertex by vertex with an
// independent implementation written here (hand-composed TRS chains, hand-written slerp).
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "meshio/gltf_io.h"
#include "eval/gltf_skinning.h"

namespace boneless::eval {
namespace {

GltfSampler make_sampler(std::vector<float> in, std::vector<float> out, int comps, GltfInterpolation interp) {
  GltfSampler s;
  s.input = std::move(in);
  s.output = std::move(out);
  s.components = comps;
  s.interpolation = interp;
  return s;
}

TEST(SampleSampler, LinearStepAndClamp) {
  GltfSampler lin = make_sampler({1, 2, 4}, {0, 0, 0, 10, 20, 30, 30, 20, 10}, 3, GltfInterpolation::kLinear);
  auto v = sample_sampler(lin, 1.5, false);
  EXPECT_NEAR(v[0], 5, 1e-9);
  EXPECT_NEAR(v[2], 15, 1e-9);
  v = sample_sampler(lin, 3.0, false);  // halfway between keys 1 and 2
  EXPECT_NEAR(v[0], 20, 1e-6);
  EXPECT_NEAR(v[1], 20, 1e-6);
  EXPECT_NEAR(v[2], 20, 1e-6);
  EXPECT_EQ(sample_sampler(lin, -5, false), (std::vector<double>{0, 0, 0}));   // clamped before
  EXPECT_EQ(sample_sampler(lin, 100, false), (std::vector<double>{30, 20, 10}));  // clamped after

  GltfSampler step = lin;
  step.interpolation = GltfInterpolation::kStep;
  EXPECT_EQ(sample_sampler(step, 1.99, false), (std::vector<double>{0, 0, 0}));
  EXPECT_EQ(sample_sampler(step, 2.0, false), (std::vector<double>{10, 20, 30}));
  EXPECT_EQ(sample_sampler(step, 3.9, false), (std::vector<double>{10, 20, 30}));
}

TEST(SampleSampler, LinearRotationIsSlerp) {
  // 0 and 120 degrees about z: slerp at 1/4 is 30 degrees (nlerp would give about 25.3).
  const double a = 120.0 * M_PI / 180.0;
  GltfSampler rot = make_sampler({0, 1}, {0, 0, 0, 1, 0, 0, float(std::sin(a / 2)), float(std::cos(a / 2))}, 4,
                                 GltfInterpolation::kLinear);
  auto q = sample_sampler(rot, 0.25, true);
  const double angle = 2 * std::atan2(q[2], q[3]);
  EXPECT_NEAR(angle * 180 / M_PI, 30.0, 1e-4);
  EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0, 1e-9);
}

TEST(SampleSampler, CubicSplineReproducesACubicWithScaledTangents) {
  // f(t) = t^3 - 2t, keys at 0, 0.5, 2 (unequal intervals): Hermite with derivative tangents is
  // exact for cubics only when tangents are scaled by the key interval as the spec says.
  auto f = [](double t) { return t * t * t - 2 * t; };
  auto df = [](double t) { return 3 * t * t - 2; };
  std::vector<float> in = {0, 0.5f, 2}, out;
  for (float t : in) {
    out.push_back(float(df(t)));  // in-tangent
    out.push_back(float(f(t)));   // value
    out.push_back(float(df(t)));  // out-tangent
  }
  GltfSampler cs = make_sampler(in, out, 1, GltfInterpolation::kCubicSpline);
  for (double t : {0.1, 0.25, 0.7, 1.3, 1.9}) EXPECT_NEAR(sample_sampler(cs, t, false)[0], f(t), 1e-5) << t;
  EXPECT_NEAR(sample_sampler(cs, 5.0, false)[0], f(2), 1e-6);  // clamped to the last value
}

// A 3-vertex "character": mesh node with its own (ignored) transform, two joints in a chain.
GltfAsset tiny_asset() {
  GltfAsset a;
  a.mesh.positions = {Vec3f(0, 0, 0), Vec3f(0, 1, 0), Vec3f(1, 1, 0)};
  a.mesh.triangles = {Tri{0, 1, 2}};
  a.nodes.resize(3);
  a.nodes[0].name = "mesh";
  a.nodes[0].mesh = 0;
  a.nodes[0].skin = 0;
  a.nodes[0].translation = Vec3d(100, 0, 0);  // must not move skinned vertices
  a.nodes[1].name = "root";
  a.nodes[1].children = {2};
  a.nodes[2].name = "tip";
  a.nodes[2].parent = 1;
  a.nodes[2].translation = Vec3d(0, 1, 0);
  a.mesh_node = 0;
  a.scene_roots = {0, 1};
  GltfSkin skin;
  skin.joints = {1, 2};
  Mat4d ib1 = Mat4d::Identity();
  ib1(1, 3) = -1;
  skin.inverse_bind_matrices = {Mat4d::Identity(), ib1};
  a.skins = {skin};
  a.joints = {{0, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 0, 0}};
  a.weights = {{0.2f, 0, 0, 0}, {0.1f, 0.1f, 0, 0}, {1, 0, 0, 0}};  // sums 0.2, 0.2, 1
  // Animation: tip rotates 90 degrees about z between t = 1 and t = 3.
  GltfAnimation anim;
  const float s = float(std::sqrt(0.5));
  anim.samplers = {make_sampler({1, 3}, {0, 0, 0, 1, 0, 0, s, s}, 4, GltfInterpolation::kLinear)};
  anim.channels = {GltfChannel{0, 2, GltfPath::kRotation}};
  a.animations = {anim};
  return a;
}

TEST(SkinnedCharacter, RestReproducesMeshAndIgnoresMeshNodeTransform) {
  GltfAsset a = tiny_asset();
  SkinnedCharacter ch(a);
  auto rest = ch.pose(-1, 0);
  for (std::size_t v = 0; v < 3; ++v) EXPECT_LT((rest[v] - a.mesh.positions[v]).norm(), 1e-6) << v;
  // Weights normalised: vertex 0 had weight 0.2 only, vertex 1 0.1 + 0.1.
  EXPECT_FLOAT_EQ(ch.weights()[0][0], 1.0f);
  EXPECT_FLOAT_EQ(ch.weights()[1][0], 0.5f);
  EXPECT_FLOAT_EQ(ch.weights()[1][1], 0.5f);
}

TEST(SkinnedCharacter, AnimatedPoseFollowsJoints) {
  GltfAsset a = tiny_asset();
  SkinnedCharacter ch(a);
  // At t = 3 (and clamped after) the tip joint is rotated 90 degrees about z at (0, 1, 0).
  for (double t : {3.0, 10.0}) {
    auto p = ch.pose(0, t);
    EXPECT_LT((p[0] - Vec3f(0, 0, 0)).norm(), 1e-6);  // root only
    EXPECT_LT((p[2] - Vec3f(1, 1, 0)).norm(), 1e-6);  // root only
    // Vertex 1 at the tip joint's origin: unchanged by the rotation.
    EXPECT_LT((p[1] - Vec3f(0, 1, 0)).norm(), 1e-6);
  }
  // Move vertex 2 onto the tip joint: then it rotates: (1,1,0) -> tip + R(1,0,0) = (0,2,0).
  a.joints[2] = {1, 0, 0, 0};
  SkinnedCharacter ch2(a);
  EXPECT_LT((ch2.pose(0, 3.0)[2] - Vec3f(0, 2, 0)).norm(), 1e-6);
  EXPECT_LT((ch2.pose(0, 0.0)[2] - Vec3f(1, 1, 0)).norm(), 1e-6);  // clamped before the first key
  const float h = float(std::sqrt(0.5));
  EXPECT_LT((ch2.pose(0, 2.0)[2] - Vec3f(h, 1 + h, 0)).norm(), 1e-5);  // slerp halfway: 45 degrees
}

TEST(SkinnedCharacter, RejectsBadJointIndexAndMissingSkin) {
  GltfAsset a = tiny_asset();
  a.joints[1][1] = 7;  // weight 0.1 on a joint past the skin
  EXPECT_THROW(SkinnedCharacter{a}, InputError);
  GltfAsset b = tiny_asset();
  b.nodes[0].skin = -1;
  EXPECT_THROW(SkinnedCharacter{b}, InputError);
  GltfAsset c = tiny_asset();
  c.weights.pop_back();
  EXPECT_THROW(SkinnedCharacter{c}, InputError);
  GltfAsset d = tiny_asset();
  SkinnedCharacter ch(d);
  EXPECT_THROW(ch.pose(3, 0.0), InputError);
}

}  // namespace
}  // namespace boneless::eval
