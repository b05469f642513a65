// Rig files: deterministic bytes, lossless round trip (decode bit-identical), and every
// truncation and corruption rejected with an InputError.
#include "solver/rig_file.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.h"
#include "solver/decoder.h"
#include "solver/humanoid_scene.h"
#include "solver/solver_test_util.h"

namespace boneless::solver {
namespace {

Rig small_rig() {
  Mesh m = test::open_cap(1);  // open: exercises boundary encodings
  m.uvs.resize(m.vertex_count());
  for (std::size_t i = 0; i < m.vertex_count(); ++i) m.uvs[i] = Vec2f(m.positions[i].x(), m.positions[i].y());
  BakeOptions o;
  o.opt_fraction = 0.3;
  return bake_rig(m, test::bindings(test::farthest_points(m, 5)), o);
}

TEST(RigFile, SameInputGivesTheSameBytesWhateverTheThreadCount) {
  const auto scene = test::make_humanoid_scene(5000);
  BakeOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const std::string a = serialize_rig(bake_rig(scene.mesh, scene.markers, one));
  const std::string b = serialize_rig(bake_rig(scene.mesh, scene.markers, two));
  EXPECT_EQ(a, b);
  EXPECT_LT(double(a.size()) / double(scene.mesh.vertex_count()), 100.0) << "rig bytes per vertex";
}

TEST(RigFile, RoundTripDecodesBitIdentically) {
  const auto scene = test::make_humanoid_scene(5000);
  auto baked = std::make_shared<Rig>(bake_rig(scene.mesh, scene.markers, {}));
  const auto path = std::filesystem::temp_directory_path() / "boneless_rig_roundtrip_test.rig";
  save_rig(*baked, path);
  auto loaded = std::make_shared<Rig>(load_rig(path));
  std::filesystem::remove(path);
  EXPECT_EQ(loaded->hierarchy, baked->hierarchy);
  EXPECT_EQ(loaded->marker_names, baked->marker_names);
  EXPECT_EQ(serialize_rig(*loaded), serialize_rig(*baked));
  Decoder a(baked), b(loaded);
  for (double t : {0.0, 0.25, 0.5}) {
    const auto targets = scene.targets(t);
    a.decode(targets);
    b.decode(targets);
    ASSERT_TRUE(std::equal(a.positions().begin(), a.positions().end(), b.positions().begin()));
  }
}

TEST(RigFile, KeepsWeldMapUvsAndVertexOrder) {
  // A mesh with a UV seam: two file vertices at one position.
  Mesh m = make_icosphere(2);
  const std::uint32_t dup = static_cast<std::uint32_t>(m.vertex_count());
  m.positions.push_back(m.positions[m.triangles[0][0]]);
  m.triangles[0][0] = dup;
  m.uvs.resize(m.vertex_count(), Vec2f(0.25f, 0.5f));
  const Rig rig = parse_rig(serialize_rig(bake_rig(m, test::bindings(test::farthest_points(m, 6)), {})), "x.rig");
  EXPECT_EQ(rig.mesh.vertex_count(), m.vertex_count());
  EXPECT_EQ(rig.mesh.uvs, m.uvs);
  EXPECT_EQ(rig.mesh.triangles, m.triangles);
  EXPECT_EQ(rig.welded_positions.size(), m.vertex_count() - 1);

  Decoder dec(std::make_shared<Rig>(rig));
  std::vector<Vec3f> targets;
  for (std::uint32_t v : rig.marker_file_vertices) targets.push_back(rig.mesh.positions[v] + Vec3f(0.1f, 0, 0));
  dec.decode(targets);
  EXPECT_EQ(dec.positions().size(), m.vertex_count());
  EXPECT_EQ(dec.positions()[dup], dec.positions()[rig.welded_to_file[rig.file_to_welded[dup]]]);
}

TEST(RigFile, EveryTruncationIsAClearError) {
  const std::string bytes = serialize_rig(small_rig());
  ASSERT_NO_THROW(parse_rig(bytes, "small.rig"));
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    try {
      parse_rig(std::string_view(bytes).substr(0, n), "small.rig");
      ADD_FAILURE() << "truncation to " << n << " bytes was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "small.rig");
      EXPECT_FALSE(e.reason().empty());
    }
  }
  EXPECT_THROW(parse_rig(bytes + "x", "small.rig"), InputError);
}

TEST(RigFile, EveryByteFlipIsAClearError) {
  const std::string bytes = serialize_rig(small_rig());
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    for (std::uint8_t mask : {std::uint8_t(0x01), std::uint8_t(0x80)}) {
      std::string bad = bytes;
      bad[i] = char(std::uint8_t(bad[i]) ^ mask);
      EXPECT_THROW(parse_rig(bad, "small.rig"), InputError) << "flip at byte " << i;
    }
  }
}

TEST(RigFile, ValidationCatchesBadContentWithValidChecksums) {
  // Rewrite a section's payload and its CRC: the semantic checks must still refuse it.
  Rig rig = small_rig();
  rig.hierarchy.levels.back().ring[0] = rig.hierarchy.levels.back().vertices[0];  // a vertex in its own ring
  EXPECT_THROW(parse_rig(serialize_rig(rig), "bad.rig"), InputError);
  Rig rig2 = small_rig();
  rig2.hierarchy.levels[0].ring[0] = 100000;  // out of range
  EXPECT_THROW(parse_rig(serialize_rig(rig2), "bad.rig"), InputError);
  Rig rig3 = small_rig();
  rig3.hierarchy.levels[0].weights[0] = NAN;
  if (rig3.hierarchy.levels[0].kinds[0] == EncodingKind::kInterior) {
    EXPECT_THROW(parse_rig(serialize_rig(rig3), "bad.rig"), InputError);
  }
  // Weld maps: two distinct positions on one welded vertex, an id out of range, an id skipped.
  Rig rig4 = small_rig();
  ASSERT_GT(rig4.file_to_welded.size(), 2u);
  rig4.file_to_welded[1] = rig4.file_to_welded[0];
  EXPECT_THROW(parse_rig(serialize_rig(rig4), "bad.rig"), InputError);
  Rig rig5 = small_rig();
  rig5.file_to_welded[0] = std::uint32_t(rig5.file_to_welded.size());
  EXPECT_THROW(parse_rig(serialize_rig(rig5), "bad.rig"), InputError);
  Rig rig6 = small_rig();
  for (std::uint32_t& w : rig6.file_to_welded)
    if (w == 0) w = 1;  // welded vertex 0 no longer used (and 1 merges two positions)
  EXPECT_THROW(parse_rig(serialize_rig(rig6), "bad.rig"), InputError);
  EXPECT_THROW(load_rig("/nonexistent/boneless.rig"), InputError);
}

}  // namespace
}  // namespace boneless::solver
