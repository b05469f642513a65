// `boneless export` to every format, end to end on a small generated character and clip: the
// MDD, USD and glTF frames are the PC2 frames (the decoder's), each read back by a decoder of its
// own; a rigidly moving clip exports the rest mesh moved rigidly (PC2 decoded from its spec
// here); `export GLB --skinned` writes the glTF's own skinning; a multi-mesh, multi-skin glTF is
// inspected, baked and measured over all its meshes through the CLI; `inspect` counts an OBJ's
// vertex records apart from its render vertices and describes a rig.
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <bit>
#include <cstdio>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "assets/humanoid.h"
#include "assets/shapes.h"
#include "eval/gltf_skinning.h"
#include "meshio/gltf_io.h"
#include "meshio/mesh_io.h"
#include "meshio/multi_mesh_gltf.h"
#include "mocap_io/c3d_writer.h"
#include "runtime/point_cache.h"
#include "runtime/usda_checker.h"
#include "solver/rig_file.h"
#include "support/run_command.h"
#include "support/test_data.h"

namespace boneless {
namespace {

namespace fs = std::filesystem;
using test::quote;
using test::run_command;

const std::string kExe = BONELESS_EXE;
// How far from the rigidly moved rest mesh a rigid clip may export, fraction of the height:
// float rounding (measured 2026-12-21: 1.5e-7 m on the 1.78 m humanoid, 1e-7 of the height).
constexpr double kRigidTolerance = 1e-5;

struct Scene {
  fs::path dir, mesh, rig, clip;
  Mesh humanoid;
};

// A 5K humanoid rig and 20 frames of its walk at 60 Hz (mm), built once.
const Scene& scene() {
  static const Scene s = [] {
    Scene s;
    s.dir = fs::temp_directory_path() / ("boneless_export_" + std::to_string(::getpid()));
    fs::create_directories(s.dir);
    s.rig = s.dir / "h.rig";
    s.clip = s.dir / "walk.c3d";
    s.mesh = s.dir / "h.ply";
    s.humanoid = make_humanoid(5000);
    write_mesh(s.humanoid, s.mesh);
    std::vector<MarkerBinding> bindings;
    for (auto& [name, v] : humanoid_landmarks(s.humanoid)) bindings.push_back({name, v});
    solver::save_rig(solver::bake_rig(s.humanoid, bindings, {}), s.rig);
    mocap::C3dWriteSpec spec;
    spec.rate = 60;
    for (const auto& m : humanoid_landmark_points()) spec.labels.push_back(m.name);
    mocap::write_c3d(s.clip, spec, 20, [](std::int64_t k, mocap::C3dFrame& f) {
      auto m = humanoid_walk_markers(double(k) / 60.0);
      f.xyz.resize(m.size());
      f.valid.assign(m.size(), 1);
      for (std::size_t i = 0; i < m.size(); ++i) f.xyz[i] = m[i] * 1000.0f;
    });
    return s;
  }();
  return s;
}

std::string slurp(const fs::path& p) { return test::read_text(p); }

float be_float(const std::string& s, std::size_t at) {
  std::uint32_t u = 0;
  for (int i = 0; i < 4; ++i) u = (u << 8) | static_cast<unsigned char>(s[at + std::size_t(i)]);
  return std::bit_cast<float>(u);
}

void expect_frames_near(const std::vector<std::vector<Vec3f>>& got, const std::vector<std::vector<Vec3f>>& want,
                        float tolerance, const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  float worst = 0;
  for (std::size_t f = 0; f < got.size(); ++f) {
    ASSERT_EQ(got[f].size(), want[f].size()) << what;
    for (std::size_t v = 0; v < got[f].size(); ++v) worst = std::max(worst, (got[f][v] - want[f][v]).norm());
  }
  EXPECT_LE(worst, tolerance) << what;
}

TEST(Export, EveryFormatHoldsTheDecodedFrames) {
  const Scene& s = scene();
  auto run = [&](const std::string& out, const std::string& flags = "") {
    auto r = run_command(kExe + " export " + quote(s.rig) + " " + quote(s.clip) + " -o " + quote(s.dir / out) +
                         " --threads 1" + flags);
    EXPECT_EQ(r.exit_code, 0) << r.err;
  };
  run("a.pc2");
  run("a.mdd");
  run("a.usda");
  run("a.glb", " --step");
  run("k.glb", " --keys 5");
  const std::vector<std::vector<Vec3f>> truth = runtime::read_pc2(s.dir / "a.pc2").frames;
  ASSERT_EQ(truth.size(), 20u);
  const std::size_t n = truth[0].size();
  const float tolerance = 1e-6f * bounding_box(s.humanoid.positions).diagonal();
  EXPECT_TRUE(fs::exists(s.dir / "a.obj"));  // the rest mesh beside the caches

  // MDD: big-endian frame count, point count, times, frames.
  const std::string mdd = slurp(s.dir / "a.mdd");
  ASSERT_EQ(mdd.size(), 8 + 20 * 4 + 20 * n * 12);
  std::vector<std::vector<Vec3f>> frames(20, std::vector<Vec3f>(n));
  for (std::size_t f = 0; f < 20; ++f)
    for (std::size_t v = 0; v < n; ++v)
      for (int c = 0; c < 3; ++c) frames[f][v][c] = be_float(mdd, 88 + (f * n + v) * 12 + std::size_t(c) * 4);
  expect_frames_near(frames, truth, 0.0f, "mdd");
  EXPECT_FLOAT_EQ(be_float(mdd, 8 + 4 * 19), float(19.0 / 60.0));

  // USD through the grammar checker.
  const usda::Layer layer = usda::parse(slurp(s.dir / "a.usda"));
  EXPECT_EQ(layer.metadata.at("timeCodesPerSecond").number, 60.0);
  const auto* points = layer.at("/Anim/Mesh")->find("points", "timeSamples");
  ASSERT_NE(points, nullptr);
  for (std::size_t f = 0; f < 20; ++f)
    for (std::size_t v = 0; v < n; ++v)
      for (int c = 0; c < 3; ++c)
        frames[f][v][c] = float(points->value.samples[f].second.items[v].items[std::size_t(c)].number);
  expect_frames_near(frames, truth, tolerance, "usda");

  // glTF: base + the target of each frame.
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &err, &warn, (s.dir / "a.glb").string())) << err;
  auto vec3s = [&](int accessor) {
    const tinygltf::Accessor& a = model.accessors[std::size_t(accessor)];
    const tinygltf::BufferView& bv = model.bufferViews[std::size_t(a.bufferView)];
    const unsigned char* d = model.buffers[0].data.data() + bv.byteOffset + a.byteOffset;
    std::vector<Vec3f> out(a.count);
    for (std::size_t i = 0; i < a.count; ++i)
      for (int c = 0; c < 3; ++c) std::memcpy(&out[i][c], d + 12 * i + 4 * std::size_t(c), 4);
    return out;
  };
  const tinygltf::Primitive& prim = model.meshes[0].primitives[0];
  ASSERT_EQ(prim.targets.size(), 20u);
  EXPECT_EQ(model.animations[0].samplers[0].interpolation, "STEP");
  const std::vector<Vec3f> base = vec3s(prim.attributes.at("POSITION"));
  for (std::size_t f = 0; f < 20; ++f) {
    const std::vector<Vec3f> d = vec3s(prim.targets[f].at("POSITION"));
    for (std::size_t v = 0; v < n; ++v) frames[f][v] = base[v] + d[v];
  }
  expect_frames_near(frames, truth, tolerance, "glb");
  tinygltf::Model keyed;
  ASSERT_TRUE(loader.LoadBinaryFromFile(&keyed, &err, &warn, (s.dir / "k.glb").string())) << err;
  EXPECT_EQ(keyed.meshes[0].primitives[0].targets.size(), 5u);
  EXPECT_EQ(keyed.animations[0].samplers[0].interpolation, "LINEAR");
}

// A PC2 file decoded here from its specification (Blender's and 3ds Max's point cache 2): a
// 32-byte header ("POINTCACHE2\0", int32 version 1, int32 points, float start frame, float
// sample rate, int32 samples), then samples x points x 3 little-endian float32.
struct Pc2 {
  std::int32_t version = 0, points = 0, samples = 0;
  float start = 0, rate = 0;
  std::vector<std::vector<Vec3d>> frames;
};
Pc2 decode_pc2(const std::string& b) {
  Pc2 p;
  auto i32 = [&](std::size_t at) {
    std::uint32_t u = 0;
    for (int i = 3; i >= 0; --i) u = (u << 8) | static_cast<unsigned char>(b[at + std::size_t(i)]);
    return std::int32_t(u);
  };
  auto f32 = [&](std::size_t at) { return std::bit_cast<float>(std::uint32_t(i32(at))); };
  if (b.size() < 32 || b.compare(0, 12, std::string("POINTCACHE2\0", 12)) != 0) return p;
  p.version = i32(12);
  p.points = i32(16);
  p.start = f32(20);
  p.rate = f32(24);
  p.samples = i32(28);
  if (p.points < 0 || p.samples < 0 || b.size() != 32 + std::size_t(p.points) * std::size_t(p.samples) * 12) return p;
  for (std::int32_t f = 0; f < p.samples; ++f) {
    std::vector<Vec3d> frame(std::size_t(p.points));
    for (std::int32_t v = 0; v < p.points; ++v)
      for (int c = 0; c < 3; ++c)
        frame[std::size_t(v)][c] = f32(32 + (std::size_t(f) * std::size_t(p.points) + std::size_t(v)) * 12 + std::size_t(c) * 4);
    p.frames.push_back(std::move(frame));
  }
  return p;
}

// The chapter's invariant, end to end: markers that move rigidly (each frame turned and moved
// as one body) leave the shape's energy at zero, so the exported mesh is the rest mesh moved by
// the same rigid motion. The clip is written in a capture's frame (z up, millimetres); the
// retargeter maps its first frame onto the rest vertices, so frame k must be R_k rest + t_k in
// the mesh's own frame. The PC2 bytes are decoded here, not by the product's reader.
TEST(Export, RigidlyMovingMarkersExportTheRestMeshMovedRigidly) {
  const Scene& s = scene();
  const auto landmarks = humanoid_landmarks(s.humanoid);
  constexpr int kFrames = 12;
  auto motion = [](int k) {
    Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
    m.translate(Vec3d(0.03 * k, 0.01 * k, -0.02 * k));
    m.rotate(Eigen::AngleAxisd(5.0 * k * M_PI / 180, Vec3d::UnitY()) * Eigen::AngleAxisd(1.5 * k * M_PI / 180, Vec3d::UnitX()));
    return m;
  };
  const fs::path clip = s.dir / "rigid.c3d", out = s.dir / "rigid.pc2";
  mocap::C3dWriteSpec spec;
  spec.rate = 30;
  for (const auto& l : landmarks) spec.labels.push_back(l.first);
  const Eigen::Matrix3d y_to_z = Eigen::AngleAxisd(M_PI / 2, Vec3d::UnitX()).toRotationMatrix();
  mocap::write_c3d(clip, spec, kFrames, [&](std::int64_t k, mocap::C3dFrame& f) {
    f.xyz.resize(landmarks.size());
    f.valid.assign(landmarks.size(), 1);
    for (std::size_t i = 0; i < landmarks.size(); ++i) {
      const Vec3d p = motion(int(k)) * s.humanoid.positions[landmarks[i].second].cast<double>();
      f.xyz[i] = (1000.0 * (y_to_z * p) + Vec3d(400, -900, 15)).cast<float>();
    }
  });
  auto r = run_command(kExe + " export " + quote(s.rig) + " " + quote(clip) + " -o " + quote(out) + " --threads 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Pc2 pc2 = decode_pc2(slurp(out));
  EXPECT_EQ(pc2.version, 1);
  ASSERT_EQ(pc2.points, std::int32_t(s.humanoid.vertex_count()));
  ASSERT_EQ(pc2.samples, kFrames);
  EXPECT_FLOAT_EQ(pc2.rate, 1.0f);  // one sample per frame
  const double height = double(bounding_box(s.humanoid.positions).extent().y());
  double worst = 0;
  for (int k = 0; k < kFrames; ++k) {
    const Eigen::Isometry3d m = motion(k);
    double frame_worst = 0;
    for (std::size_t v = 0; v < s.humanoid.vertex_count(); ++v)
      frame_worst = std::max(frame_worst, (pc2.frames[std::size_t(k)][v] - m * s.humanoid.positions[v].cast<double>()).norm());
    worst = std::max(worst, frame_worst);
    EXPECT_LT(frame_worst, kRigidTolerance * height) << "frame " << k;
  }
  std::printf("rigid clip: largest vertex distance from the rigidly moved rest mesh %.3g (%.4f %% of height)\n", worst,
              100.0 * worst / height);
  // The motion is large (60 degrees about up by the last frame): a mesh left at rest fails.
  double still = 0;
  for (std::size_t v = 0; v < s.humanoid.vertex_count(); ++v)
    still = std::max(still, (motion(kFrames - 1) * s.humanoid.positions[v].cast<double>() - s.humanoid.positions[v].cast<double>()).norm());
  EXPECT_GT(still, 100 * kRigidTolerance * height);
}

TEST(Export, BadOutputsFailCleanly) {
  const Scene& s = scene();
  const fs::path out = s.dir / "keep.glb";
  std::ofstream(out) << "old";
  auto r = run_command(kExe + " export " + quote(s.rig) + " " + quote(s.clip) + " -o " + quote(out) + " --keys 1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(slurp(out), "old");
  EXPECT_EQ(run_command(kExe + " export " + quote(s.rig) + " -o " + quote(s.dir / "x.mdd")).exit_code, 2);
  EXPECT_EQ(run_command(kExe + " export " + quote(s.rig) + " " + quote(s.clip) + " -o " + quote(s.dir / "x.fbx")).exit_code, 2);
}

TEST(Export, InspectCountsFileVerticesApartFromRenderVerticesAndDescribesARig) {
  const Scene& s = scene();
  // Four positions, six corners with their own UVs: 4 vertices, 6 render vertices.
  const fs::path obj = s.dir / "seams.obj";
  std::ofstream(obj) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\nvt 0.5 0\nvt 0 0.5\n"
                        "f 1/1 2/2 3/3\nf 2/5 4/4 3/6\n";
  auto r = run_command(kExe + " inspect --json " + quote(obj));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["vertices"].get<int>(), 4);
  EXPECT_EQ(j["render_vertices"].get<int>(), 6);
  auto rig = run_command(kExe + " inspect --json " + quote(s.rig));
  ASSERT_EQ(rig.exit_code, 0) << rig.err;
  const auto k = nlohmann::json::parse(rig.out);
  const solver::Rig loaded = solver::load_rig(s.rig);
  EXPECT_EQ(k["format"], "rig");
  EXPECT_EQ(k["version"].get<unsigned>(), solver::kRigFileVersion);
  EXPECT_EQ(k["render_vertices"].get<std::size_t>(), loaded.mesh.vertex_count());
  EXPECT_EQ(k["markers"].get<std::size_t>(), loaded.marker_count());
  EXPECT_EQ(k["levels"].get<std::size_t>(), loaded.hierarchy.levels.size());
  EXPECT_GT(k["optimisation_level"]["vertices"].get<std::size_t>(), 0u);
  auto text = run_command(kExe + " inspect " + quote(s.rig));
  EXPECT_NE(text.out.find("rig version"), std::string::npos) << text.out;
}

TEST(Export, AMultiMeshMultiSkinGltfIsReadBakedAndMeasuredWhole) {
  const Scene& s = scene();
  const test::Character c = test::build();
  const fs::path glb = test::write_glb(c.model, "cli_multi");
  const GltfAsset asset = read_gltf(glb);
  auto r = run_command(kExe + " inspect --json " + quote(glb));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["render_vertices"].get<std::size_t>(), asset.mesh.vertex_count());
  EXPECT_EQ(j["instances"].size(), 5u);
  EXPECT_EQ(j["meshes_read"].get<int>(), 4);
  EXPECT_EQ(j["primitives_read"].get<int>(), 6);
  EXPECT_EQ(j["skins_read"].get<int>(), 2);
  // Baked whole: markers suggested over every part, the rig keeps every vertex.
  const fs::path map = s.dir / "multi.json", rig = s.dir / "multi.rig";
  ASSERT_EQ(run_command(kExe + " markers suggest " + quote(glb) + " --count 40 -o " + quote(map)).exit_code, 0);
  auto b = run_command(kExe + " bake " + quote(glb) + " --markers " + quote(map) + " -o " + quote(rig));
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(solver::load_rig(rig).mesh.vertex_count(), asset.mesh.vertex_count());
  // Accuracy over all meshes: every vertex is compared with the skinned truth.
  auto a = run_command(kExe + " accuracy " + quote(glb) + " --markers 40 --fps 10 --no-laplacian --json");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const auto acc = nlohmann::json::parse(a.out);
  EXPECT_EQ(acc["vertices"].get<std::size_t>(), asset.mesh.vertex_count());
  // The glTF's own skinning, sampled at 10 fps over its 1 s: 11 frames of every vertex.
  const fs::path truth = s.dir / "multi_truth.pc2";
  auto e = run_command(kExe + " export " + quote(glb) + " --skinned --fps 10 -o " + quote(truth));
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const runtime::PointCache cache = runtime::read_pc2(truth);
  ASSERT_EQ(cache.frames.size(), 11u);
  const eval::SkinnedCharacter character(asset);
  for (std::size_t f : {std::size_t(0), std::size_t(5), std::size_t(10)}) {
    const std::vector<Vec3f> want = character.pose(0, double(f) / 10.0);
    float worst = 0;
    for (std::size_t v = 0; v < want.size(); ++v) worst = std::max(worst, (cache.frames[f][v] - want[v]).norm());
    EXPECT_LT(worst, 1e-6f) << f;
  }
  fs::remove(glb);
}

}  // namespace
}  // namespace boneless
