// A character split over several meshes, skins and materials, as DCC exporters write it, built
// here with tinygltf: every mesh instance of the default scene is read (a mesh instanced twice
// twice, a node outside the scene not at all), each vertex maps back to its (mesh, primitive,
// vertex), unskinned instances carry their world transform, every material keeps its texture,
// and the skinned ground truth (eval/gltf_skinning.h) poses every part: skinned parts through
// their own skin, a rigid part on the joint it hangs from. The accuracy harness then bakes,
// decodes and measures over all of them. A Draco-compressed primitive (written with the Draco
// library's own glTF encoder) decodes to the same geometry, and an unsupported required
// extension is refused by name.
#include <draco/io/gltf_encoder.h>
#include <draco/mesh/triangle_soup_mesh_builder.h>
#include <gtest/gtest.h>
#include <tiny_gltf.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <fstream>
#include <numbers>

#include "core/error.h"
#include "eval/accuracy.h"
#include "eval/gltf_skinning.h"
#include "meshio/gltf_io.h"
#include "meshio/multi_mesh_gltf.h"

namespace boneless {
namespace {

namespace fs = std::filesystem;
using test::build;
using test::Character;
using test::cylinder;
using test::Part;
using test::write_glb;

TEST(GltfMultiMesh, EveryMeshInstanceOfTheSceneIsRead) {
  const Character c = build();
  const fs::path path = write_glb(c.model, "multi");
  const GltfAsset a = read_gltf(path);
  const std::size_t expected = c.legs.positions.size() + c.torso_front.positions.size() + c.torso_back.positions.size() +
                               c.hat.positions.size() + 2 * c.prop.positions.size();
  EXPECT_EQ(a.mesh.vertex_count(), expected);
  EXPECT_EQ(a.stats.file_vertices, expected);
  const std::size_t triangles = (c.legs.indices.size() + c.torso_front.indices.size() + c.torso_back.indices.size() +
                                 c.hat.indices.size() + 2 * c.prop.indices.size()) / 3;
  EXPECT_EQ(a.mesh.triangle_count(), triangles);
  ASSERT_EQ(a.instances.size(), 5u);  // legs, torso, prop A, prop B, hat; not node 9
  EXPECT_EQ(a.meshes_read, 4);
  EXPECT_EQ(a.primitives_read, 6);
  EXPECT_EQ(a.skins_read, 2);
  for (const auto& inst : a.instances) EXPECT_NE(inst.node, 9);

  // Each vertex maps back to its primitive's own attribute, through the instance's transform
  // when unskinned and as stored when skinned.
  const Part* parts[4][2] = {{&c.legs, nullptr}, {&c.torso_front, &c.torso_back}, {&c.hat, nullptr}, {&c.prop, nullptr}};
  ASSERT_EQ(a.vertex_source.size(), expected);
  for (std::uint32_t v = 0; v < expected; ++v) {
    const GltfVertexSource& s = a.vertex_source[v];
    const Vec3f stored = parts[s.mesh][s.primitive]->positions[s.vertex];
    const GltfMeshInstance& inst = a.instances[std::size_t(a.instance_of(v))];
    EXPECT_EQ(inst.mesh, s.mesh);
    Vec3f want = stored;
    if (inst.skin < 0) want = (a.world_matrix(inst.node) * stored.cast<double>().homogeneous()).head<3>().cast<float>();
    EXPECT_NEAR((a.mesh.positions[v] - want).norm(), 0.0f, 1e-6f) << v;
  }
  // Materials: one label per primitive, named by its material; both textures kept.
  ASSERT_EQ(a.mesh.label_names.size(), 6u);
  ASSERT_EQ(a.label_material.size(), 6u);
  std::size_t label = 0;
  for (const GltfMeshInstance& inst : a.instances)
    for (const GltfPrimitiveRange& range : inst.primitives) {
      EXPECT_EQ(a.label_material[label], range.material);
      EXPECT_EQ(a.mesh.label_names[label], c.model.materials[std::size_t(range.material)].name);
      for (std::uint32_t t = range.first_triangle; t < range.first_triangle + range.triangle_count; ++t)
        EXPECT_EQ(a.mesh.face_labels[t], label);
      ++label;
    }
  ASSERT_EQ(a.materials.size(), 3u);
  EXPECT_EQ(a.materials[0].base_color_image.back(), 1);
  EXPECT_EQ(a.materials[1].base_color_image.back(), 2);
  EXPECT_TRUE(a.materials[2].base_color_image.empty());
  EXPECT_EQ(a.mesh.base_color_image.back(), 1);  // the first textured primitive's
  // Joints: both skins combined, then the rigid instances.
  ASSERT_EQ(a.joints.size(), expected);
  EXPECT_EQ(a.skin_joints.joints.size(), 2u + 2u + 3u);
  fs::remove(path);
}

// Independent ground truth for the test character at time t.
std::vector<Vec3f> expected_pose(const Character& c, const GltfAsset& a, double t) {
  const double angle = 0.7 * t;  // slerp between identity and 0.7 rad about z is linear in angle
  const Eigen::Affine3d hip(Eigen::Translation3d(0.3 * t, 0, 0));
  const Eigen::Affine3d waist = hip * Eigen::Translation3d(0, 1, 0) * Eigen::AngleAxisd(angle, Vec3d::UnitZ());
  const Eigen::Affine3d neck = waist * Eigen::Translation3d(0, 1, 0);
  const Eigen::Affine3d bind_hip = Eigen::Affine3d::Identity(), bind_waist(Eigen::Translation3d(0, 1, 0)),
                        bind_neck(Eigen::Translation3d(0, 2, 0));
  std::vector<Vec3f> out;
  auto lbs = [&](const Part& p, const Eigen::Affine3d& j0, const Eigen::Affine3d& b0, const Eigen::Affine3d& j1,
                 const Eigen::Affine3d& b1, float y0, float y1) {
    for (const Vec3f& v : p.positions) {
      const double s = std::clamp((v.y() - y0) / (y1 - y0), 0.0f, 1.0f);
      const Vec3d q = v.cast<double>();
      out.push_back(((1 - s) * (j0 * b0.inverse() * q) + s * (j1 * b1.inverse() * q)).cast<float>());
    }
  };
  for (const GltfMeshInstance& inst : a.instances) {
    if (inst.mesh == 0) lbs(c.legs, hip, bind_hip, waist, bind_waist, 0, 1);
    if (inst.mesh == 1) {
      lbs(c.torso_front, waist, bind_waist, neck, bind_neck, 1, 2);
      lbs(c.torso_back, waist, bind_waist, neck, bind_neck, 1, 2);
    }
    if (inst.mesh == 2)
      for (const Vec3f& v : c.hat.positions)
        out.push_back((neck * Eigen::Translation3d(0, 0.2, 0) * v.cast<double>()).cast<float>());
    if (inst.mesh == 3)
      for (std::uint32_t k = 0; k < inst.vertex_count; ++k) out.push_back(a.mesh.positions[inst.first_vertex + k]);
  }
  return out;
}

TEST(GltfMultiMesh, TheSkinnedGroundTruthPosesEveryPart) {
  const Character c = build();
  const fs::path path = write_glb(c.model, "multi_pose");
  const GltfAsset a = read_gltf(path);
  const eval::SkinnedCharacter character(a, path.string());
  for (double t : {0.0, 0.5, 1.0}) {
    const std::vector<Vec3f> got = character.pose(0, t), want = expected_pose(c, a, t);
    ASSERT_EQ(got.size(), want.size());
    double worst = 0;
    for (std::size_t v = 0; v < got.size(); ++v) worst = std::max(worst, double((got[v] - want[v]).norm()));
    EXPECT_LT(worst, 1e-5) << "t = " << t;
  }
  fs::remove(path);
}

TEST(GltfMultiMesh, AccuracyIsMeasuredOverAllMeshes) {
  const Character c = build();
  const fs::path path = write_glb(c.model, "multi_accuracy");
  const GltfAsset a = read_gltf(path);
  eval::AccuracyOptions o;
  o.markers = 40;
  o.fps = 10;
  o.laplacian = false;
  const eval::AccuracyReport r = eval::run_accuracy(a, o, path.string());
  EXPECT_EQ(r.vertices, a.mesh.vertex_count());
  EXPECT_EQ(r.frames.size(), 11u);
  EXPECT_EQ(r.frames_fell_back, 0u);
  // The harness compares every vertex of every part with the truth. Measured: mean 6.4 %, max
  // 38.7 % of the height (the separate props and hat carry few markers, so they follow the
  // nearest ones); a truth that misplaced a part (a rigid part without its node transform, a
  // skinned one through the wrong skin) is off by a part's offset, 100 % of the height and more.
  EXPECT_TRUE(std::isfinite(r.boneless.mean_error_pct));
  EXPECT_LT(r.boneless.mean_error_pct, 12.0);
  EXPECT_LT(r.boneless.max_error_pct, 80.0);
  std::printf("multi-mesh accuracy: mean %.3f %%, max %.3f %% over %zu vertices in %zu parts\n", r.boneless.mean_error_pct,
              r.boneless.max_error_pct, r.vertices, r.components);
  fs::remove(path);
}

TEST(GltfMultiMesh, DracoCompressedPrimitivesDecode) {
  const Part p = cylinder(0.0f, 1.0f, 0.3f);
  draco::TriangleSoupMeshBuilder builder;
  builder.Start(int(p.indices.size() / 3));
  const int pos = builder.AddAttribute(draco::GeometryAttribute::POSITION, 3, draco::DT_FLOAT32);
  for (std::size_t f = 0; f < p.indices.size() / 3; ++f) {
    const Vec3f& a = p.positions[p.indices[3 * f]];
    const Vec3f& b = p.positions[p.indices[3 * f + 1]];
    const Vec3f& cc = p.positions[p.indices[3 * f + 2]];
    builder.SetAttributeValuesForFace(pos, draco::FaceIndex(std::uint32_t(f)), a.data(), b.data(), cc.data());
  }
  std::unique_ptr<draco::Mesh> mesh = builder.Finalize();
  ASSERT_TRUE(mesh);
  draco::GltfEncoder encoder;
  draco::EncoderBuffer out;
  mesh->SetCompressionEnabled(true);
  ASSERT_TRUE(encoder.EncodeToBuffer(*mesh, &out).ok());
  const std::string bytes(out.data(), out.size());
  ASSERT_NE(bytes.find("KHR_draco_mesh_compression"), std::string::npos);
  const GltfAsset a = parse_gltf(bytes, "draco.glb", {});
  ASSERT_EQ(a.instances.size(), 1u);
  EXPECT_TRUE(a.instances[0].primitives[0].draco);
  EXPECT_EQ(a.mesh.triangle_count(), p.indices.size() / 3);
  // Draco reorders triangles and vertices: every decoded triangle must be one of the original's,
  // same orientation, to the quantisation Draco applied (default 11 bits over the extent).
  const float tolerance = 1.0f / 1024.0f;
  const std::size_t n = p.indices.size() / 3;
  std::vector<bool> used(n, false);
  for (std::size_t t = 0; t < a.mesh.triangle_count(); ++t) {
    bool found = false;
    for (std::size_t o = 0; o < n && !found; ++o)
      for (int r = 0; r < 3 && !found; ++r) {
        bool all = !used[o];
        for (int k = 0; k < 3 && all; ++k) {
          const Vec3f got = a.mesh.positions[a.mesh.triangles[t][k]];
          const Vec3f want = p.positions[p.indices[3 * o + std::size_t((k + r) % 3)]];
          all = (got - want).norm() < tolerance;
        }
        if (all) found = used[o] = true;
      }
    EXPECT_TRUE(found) << "decoded triangle " << t << " is none of the original's";
  }
}

TEST(GltfMultiMesh, AnUnsupportedRequiredExtensionIsRefusedByName) {
  Character c = build();
  c.model.extensionsUsed = {"EXT_meshopt_compression"};
  c.model.extensionsRequired = {"EXT_meshopt_compression"};
  const fs::path path = write_glb(c.model, "meshopt");
  try {
    (void)read_gltf(path);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("EXT_meshopt_compression"), std::string::npos) << e.what();
  }
  fs::remove(path);
}

}  // namespace
}  // namespace boneless
