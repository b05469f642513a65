// Animated-mesh outputs (runtime/animation_writer.h): every format read back by an independent
// decoder here (MDD big-endian by hand, glTF through tinygltf, USD through the grammar checker in
// usda_checker.h) gives the frames that were written; the USD text matches a golden file; a
// failed or abandoned export never leaves a partial file or destroys an existing one.
#include "runtime/animation_writer.h"

#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "runtime/point_cache.h"
#include "runtime/usda_checker.h"

namespace boneless::runtime {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path temp_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("boneless_anim_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A tetrahedron with UVs and an "embedded" texture (PNG signature + payload).
Mesh tetrahedron() {
  Mesh m;
  m.positions = {Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(0, 1, 0), Vec3f(0, 0, 1)};
  m.triangles = {Tri{0, 2, 1}, Tri{0, 1, 3}, Tri{0, 3, 2}, Tri{1, 2, 3}};
  m.uvs = {Vec2f(0, 0), Vec2f(1, 0), Vec2f(0, 1), Vec2f(0.5f, 0.25f)};
  m.base_color_image = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 1, 2, 3};
  return m;
}

// Frame f of a test animation: a shear growing with f, plus a per-vertex wobble.
std::vector<Vec3f> pose(const Mesh& m, std::size_t f) {
  std::vector<Vec3f> p = m.positions;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p[i].x() += 0.1f * float(f) * p[i].y();
    p[i].z() += 0.01f * std::sin(float(f + i));
  }
  return p;
}

void write_all(const fs::path& path, const Mesh& m, AnimationOptions o) {
  auto w = open_animation_writer(path, m, o);
  for (std::size_t f = 0; f < o.frame_count; ++f) w->write_frame(pose(m, f));
  w->close();
}

float be_float(const std::string& s, std::size_t at) {
  std::uint32_t u = 0;
  for (int i = 0; i < 4; ++i) u = (u << 8) | static_cast<unsigned char>(s[at + std::size_t(i)]);
  return std::bit_cast<float>(u);
}
std::int32_t be_int(const std::string& s, std::size_t at) { return std::bit_cast<std::int32_t>(be_float(s, at)); }

TEST(AnimationWriter, FormatComesFromTheExtension) {
  EXPECT_EQ(animation_format_of("a.pc2"), AnimationFormat::kPc2);
  EXPECT_EQ(animation_format_of("a.MDD"), AnimationFormat::kMdd);
  EXPECT_EQ(animation_format_of("dir/a.usda"), AnimationFormat::kUsda);
  EXPECT_EQ(animation_format_of("a.glb"), AnimationFormat::kGlb);
  EXPECT_THROW(animation_format_of("a.fbx"), InputError);
}

TEST(AnimationWriter, MddIsBigEndianWithTimesAndEveryFrame) {
  const fs::path dir = temp_dir("mdd");
  const Mesh m = tetrahedron();
  write_all(dir / "a.mdd", m, {.fps = 120, .frame_count = 5});
  const std::string s = slurp(dir / "a.mdd");
  ASSERT_EQ(s.size(), 8 + 5 * 4 + 5 * 4 * 12u);
  EXPECT_EQ(be_int(s, 0), 5);
  EXPECT_EQ(be_int(s, 4), 4);
  for (std::size_t f = 0; f < 5; ++f) EXPECT_FLOAT_EQ(be_float(s, 8 + 4 * f), float(double(f) / 120.0));
  for (std::size_t f = 0; f < 5; ++f) {
    const auto p = pose(m, f);
    for (std::size_t v = 0; v < 4; ++v)
      for (int c = 0; c < 3; ++c) EXPECT_EQ(be_float(s, 28 + (f * 4 + v) * 12 + std::size_t(c) * 4), p[v][c]);
  }
}

TEST(AnimationWriter, Pc2ThroughTheFactoryHoldsEveryFrame) {
  const fs::path dir = temp_dir("pc2");
  const Mesh m = tetrahedron();
  write_all(dir / "a.pc2", m, {.fps = 30, .frame_count = 3});
  const PointCache c = read_pc2(dir / "a.pc2");
  ASSERT_EQ(c.frames.size(), 3u);
  for (std::size_t f = 0; f < 3; ++f) EXPECT_EQ(c.frames[f], pose(m, f));
}

// Positions of glTF frame `key` as a reader sees them: base + target displacement.
std::vector<Vec3f> gltf_target_positions(const tinygltf::Model& model, int target) {
  auto read_vec3 = [&](int accessor) {
    const tinygltf::Accessor& a = model.accessors[std::size_t(accessor)];
    const tinygltf::BufferView& v = model.bufferViews[std::size_t(a.bufferView)];
    const unsigned char* d = model.buffers[std::size_t(v.buffer)].data.data() + v.byteOffset + a.byteOffset;
    std::vector<float> f(a.count * 3);
    std::memcpy(f.data(), d, a.count * 12);
    std::vector<Vec3f> out;
    for (std::size_t i = 0; i < a.count; ++i) out.emplace_back(f[3 * i], f[3 * i + 1], f[3 * i + 2]);
    return out;
  };
  const tinygltf::Primitive& p = model.meshes[0].primitives[0];
  std::vector<Vec3f> base = read_vec3(p.attributes.at("POSITION"));
  if (target >= 0) {
    const std::vector<Vec3f> d = read_vec3(p.targets[std::size_t(target)].at("POSITION"));
    for (std::size_t i = 0; i < base.size(); ++i) base[i] += d[i];
  }
  return base;
}

tinygltf::Model load_glb(const fs::path& path) {
  tinygltf::TinyGLTF loader;
  // The test texture is a PNG signature, not an image: keep the bytes, decode nothing.
  loader.SetImageLoader([](tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int,
                           void*) { return true; },
                        nullptr);
  tinygltf::Model model;
  std::string err, warn;
  EXPECT_TRUE(loader.LoadBinaryFromFile(&model, &err, &warn, path.string())) << err;
  return model;
}

TEST(AnimationWriter, GlbHasOneMorphTargetPerFrameAndAWeightsChannel) {
  const fs::path dir = temp_dir("glb");
  const Mesh m = tetrahedron();
  write_all(dir / "a.glb", m, {.fps = 24, .frame_count = 6, .step = true});
  const tinygltf::Model model = load_glb(dir / "a.glb");
  ASSERT_EQ(model.meshes.size(), 1u);
  const tinygltf::Primitive& prim = model.meshes[0].primitives[0];
  ASSERT_EQ(prim.targets.size(), 6u);
  EXPECT_EQ(model.meshes[0].weights.size(), 6u);
  EXPECT_EQ(gltf_target_positions(model, -1), m.positions);
  for (int f = 0; f < 6; ++f) {
    const auto got = gltf_target_positions(model, f);
    const auto want = pose(m, std::size_t(f));
    for (std::size_t i = 0; i < got.size(); ++i) EXPECT_NEAR((got[i] - want[i]).norm(), 0.0f, 1e-6f);
    // Morph-target POSITION accessors must carry min/max (glTF 2.0, 3.7.2.2).
    const tinygltf::Accessor& a = model.accessors[std::size_t(prim.targets[std::size_t(f)].at("POSITION"))];
    EXPECT_EQ(a.minValues.size(), 3u);
    EXPECT_EQ(a.maxValues.size(), 3u);
  }
  ASSERT_EQ(model.animations.size(), 1u);
  const auto& anim = model.animations[0];
  EXPECT_EQ(anim.channels[0].target_path, "weights");
  EXPECT_EQ(anim.samplers[0].interpolation, "STEP");
  const tinygltf::Accessor& times = model.accessors[std::size_t(anim.samplers[0].input)];
  EXPECT_EQ(times.count, 6u);
  EXPECT_NEAR(times.maxValues[0], 5.0 / 24.0, 1e-6);
  // The texture stays, embedded.
  ASSERT_EQ(model.images.size(), 1u);
  EXPECT_EQ(model.images[0].mimeType, "image/png");
  EXPECT_EQ(prim.attributes.count("TEXCOORD_0"), 1u);
}

TEST(AnimationWriter, GlbKeysSpreadOverTheClipIncludingBothEnds) {
  EXPECT_EQ(glb_key_frames(5, 3), (std::vector<std::size_t>{0, 2, 4}));
  EXPECT_EQ(glb_key_frames(10, 2), (std::vector<std::size_t>{0, 9}));
  EXPECT_EQ(glb_key_frames(4, 0), (std::vector<std::size_t>{0, 1, 2, 3}));
  const fs::path dir = temp_dir("glbkeys");
  const Mesh m = tetrahedron();
  write_all(dir / "k.glb", m, {.fps = 10, .frame_count = 9, .keys = 3});
  const tinygltf::Model model = load_glb(dir / "k.glb");
  ASSERT_EQ(model.meshes[0].primitives[0].targets.size(), 3u);
  EXPECT_EQ(model.animations[0].samplers[0].interpolation, "LINEAR");
  const auto key1 = gltf_target_positions(model, 1), want = pose(m, 4);
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR((key1[i] - want[i]).norm(), 0.0f, 1e-6f);
  EXPECT_THROW(open_animation_writer(dir / "bad.glb", m, {.fps = 10, .frame_count = 9, .keys = 1}), InputError);
  EXPECT_THROW(open_animation_writer(dir / "bad.glb", m, {.fps = 10, .frame_count = 9, .keys = 10}), InputError);
  EXPECT_THROW(open_animation_writer(dir / "bad.glb", m, {.fps = 10, .frame_count = kMaxGlbTargets + 1}), InputError);
}

// The mesh-level rules a USD reader relies on, checked on the parsed layer.
void check_usd_mesh(const usda::Layer& layer, std::size_t vertices, std::size_t frames, double fps) {
  ASSERT_EQ(layer.metadata.at("timeCodesPerSecond").number, fps);
  EXPECT_EQ(layer.metadata.at("upAxis").text, "Y");
  EXPECT_EQ(layer.metadata.at("metersPerUnit").number, 1.0);
  EXPECT_EQ(layer.metadata.at("startTimeCode").number, 0.0);
  EXPECT_EQ(layer.metadata.at("endTimeCode").number, double(frames - 1));
  const usda::Prim* mesh = layer.at("/" + layer.metadata.at("defaultPrim").text + "/Mesh");
  ASSERT_NE(mesh, nullptr);
  EXPECT_EQ(mesh->type, "Mesh");
  const auto* counts = mesh->find("faceVertexCounts");
  const auto* indices = mesh->find("faceVertexIndices");
  ASSERT_TRUE(counts && indices);
  std::size_t corners = 0;
  for (const auto& c : counts->value.items) corners += std::size_t(c.number);
  EXPECT_EQ(corners, indices->value.items.size());
  for (const auto& i : indices->value.items) EXPECT_LT(i.number, double(vertices));
  const auto* points = mesh->find("points", "timeSamples");
  const auto* normals = mesh->find("normals", "timeSamples");
  const auto* extent = mesh->find("extent", "timeSamples");
  ASSERT_TRUE(points && normals && extent);
  ASSERT_EQ(points->value.samples.size(), frames);
  ASSERT_EQ(normals->value.samples.size(), frames);
  for (std::size_t f = 0; f < frames; ++f) {
    EXPECT_EQ(points->value.samples[f].first, double(f));
    ASSERT_EQ(points->value.samples[f].second.items.size(), vertices);
    ASSERT_EQ(normals->value.samples[f].second.items.size(), vertices);
    for (const auto& n : normals->value.samples[f].second.items) {
      const double len = std::hypot(n.items[0].number, n.items[1].number, n.items[2].number);
      EXPECT_NEAR(len, 1.0, 1e-5);
    }
    const auto& box = extent->value.samples[f].second.items;
    for (const auto& p : points->value.samples[f].second.items)
      for (int c = 0; c < 3; ++c) {
        EXPECT_GE(p.items[std::size_t(c)].number, box[0].items[std::size_t(c)].number);
        EXPECT_LE(p.items[std::size_t(c)].number, box[1].items[std::size_t(c)].number);
      }
  }
  const auto* st = mesh->find("primvars:st");
  ASSERT_NE(st, nullptr);
  EXPECT_EQ(st->type, "texCoord2f[]");
  EXPECT_EQ(st->value.items.size(), vertices);
  EXPECT_EQ(st->metadata.at("interpolation").text, "vertex");
}

TEST(AnimationWriter, UsdaParsesByTheGrammarAndMatchesTheGoldenFile) {
  const fs::path dir = temp_dir("usd");
  const Mesh m = tetrahedron();
  write_all(dir / "tetra.usda", m, {.fps = 24, .frame_count = 3});
  const std::string text = slurp(dir / "tetra.usda");
  const usda::Layer layer = usda::parse(text);
  check_usd_mesh(layer, 4, 3, 24);
  // Frame values read back exactly (shortest round-trip decimals).
  const auto* points = layer.at("/Anim/Mesh")->find("points", "timeSamples");
  for (std::size_t f = 0; f < 3; ++f) {
    const auto want = pose(m, f);
    for (std::size_t v = 0; v < 4; ++v)
      for (int c = 0; c < 3; ++c)
        EXPECT_EQ(float(points->value.samples[f].second.items[v].items[std::size_t(c)].number), want[v][c]);
  }
  // The texture went beside the layer and the material reads it.
  EXPECT_EQ(slurp(dir / "tetra_basecolor.png"), std::string(m.base_color_image.begin(), m.base_color_image.end()));
  const usda::Prim* tex = layer.at("/Anim/Looks/Material/Texture");
  ASSERT_NE(tex, nullptr);
  EXPECT_EQ(tex->find("inputs:file")->value.text, "tetra_basecolor.png");
  EXPECT_EQ(layer.at("/Anim/Looks/Material/Surface")->find("info:id")->value.text, "UsdPreviewSurface");

  const fs::path golden = fs::path(BONELESS_TEST_SOURCE_DIR) / "golden" / "tetra.usda";
  if (std::getenv("BONELESS_UPDATE_GOLDEN")) {
    std::ofstream(golden, std::ios::binary) << text;
  }
  EXPECT_EQ(text, slurp(golden)) << "regenerate with BONELESS_UPDATE_GOLDEN=1 after checking the difference";
}

TEST(AnimationWriter, UsdaCheckerRejectsWhatTheGrammarForbids) {
  const std::string good = slurp(fs::path(BONELESS_TEST_SOURCE_DIR) / "golden" / "tetra.usda");
  ASSERT_NO_THROW(usda::parse(good));
  auto broken = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const std::size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    s.replace(at, from.size(), to);
    return s;
  };
  EXPECT_THROW(usda::parse(broken("#usda 1.0", "#usda 2.0")), std::runtime_error);
  EXPECT_THROW(usda::parse(broken("[(0, 0, 0), (1, 0, 0)", "[(0, 0), (1, 0, 0)")), std::runtime_error);
  EXPECT_THROW(usda::parse(broken("Surface.outputs:surface>", "Nowhere.outputs:surface>")), std::runtime_error);
  EXPECT_THROW(usda::parse(broken("int[] faceVertexCounts = [3", "int[] faceVertexCounts = [3.5")), std::runtime_error);
  EXPECT_THROW(usda::parse(broken("            1: [", "            0: [")), std::runtime_error);
  EXPECT_THROW(usda::parse(good.substr(0, good.size() - 3)), std::runtime_error);
}

TEST(AnimationWriter, AFailedExportLeavesTheTargetUntouched) {
  const fs::path dir = temp_dir("fail");
  const Mesh m = tetrahedron();
  for (const char* name : {"a.mdd", "a.usda", "a.glb", "a.pc2"}) {
    const fs::path target = dir / name;
    std::ofstream(target) << "precious";
    {
      auto w = open_animation_writer(target, m, {.fps = 30, .frame_count = 3});
      w->write_frame(pose(m, 0));
      EXPECT_THROW(w->write_frame(std::vector<Vec3f>(3)), std::invalid_argument);
      EXPECT_THROW(w->close(), InputError) << name;  // 1 of 3 frames
    }
    {
      auto w = open_animation_writer(target, m, {.fps = 30, .frame_count = 3});
      w->write_frame(pose(m, 0));
    }  // abandoned
    EXPECT_EQ(slurp(target), "precious") << name;
    std::size_t files = 0;
    for (const auto& e : fs::directory_iterator(dir)) files += e.path().filename().string().rfind(name, 0) == 0;
    EXPECT_EQ(files, 1u) << name << ": a temporary file was left behind";
  }
  EXPECT_THROW(open_animation_writer(dir / "a.mdd", m, {.fps = 30, .frame_count = 0}), InputError);
  EXPECT_THROW(open_animation_writer(dir / "a.mdd", m, {.fps = 0, .frame_count = 2}), InputError);
  EXPECT_THROW(open_animation_writer(dir / "a.mdd", Mesh{}, {.fps = 30, .frame_count = 2}), InputError);
}

}  // namespace
}  // namespace boneless::runtime
