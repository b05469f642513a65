// Rig files: deterministic bytes, lossless round trip (decode bit-identical), and every
// truncation and corruption rejected with an InputError.
#include "solver/rig_file.h"

#include <gtest/gtest.h>

#include <cstring>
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

// A rig whose mesh carries an embedded base-colour image (any bytes: the rig stores them as is).
Rig small_rig_with_image() {
  Rig rig = small_rig();
  rig.mesh.base_color_texture = "embedded:0";
  rig.mesh.base_color_image = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  for (int i = 0; i < 300; ++i) rig.mesh.base_color_image.push_back(std::uint8_t(i * 37 + 11));
  return rig;
}

std::uint32_t read_u32(const std::string& b, std::size_t at) {
  std::uint32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}
void write_u32(std::string& b, std::size_t at, std::uint32_t v) { std::memcpy(b.data() + at, &v, 4); }

// Byte offset of the header of section `index` (0 = MESH ... 4 = IMAG).
std::size_t section_at(const std::string& b, int index) {
  std::size_t pos = 32;
  for (int s = 0; s < index; ++s) {
    std::uint64_t size;
    std::memcpy(&size, b.data() + pos + 8, 8);
    pos += 16 + size;
  }
  return pos;
}

// Replaces section `index`'s payload, fixing its CRC, the header's file size and the header CRC,
// so only the semantic checks can refuse the result.
std::string with_payload(const std::string& b, int index, const std::string& payload) {
  const std::size_t at = section_at(b, index);
  std::uint64_t size;
  std::memcpy(&size, b.data() + at + 8, 8);
  std::string out = b.substr(0, at + 16) + payload + b.substr(at + 16 + size);
  write_u32(out, at + 4, crc32(payload));
  const std::uint64_t new_size = payload.size(), total = out.size();
  std::memcpy(out.data() + at + 8, &new_size, 8);
  std::memcpy(out.data() + 16, &total, 8);
  write_u32(out, 24, crc32(std::string_view(out).substr(0, 24)));
  return out;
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
  EXPECT_EQ(loaded->markers, baked->markers);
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
  for (std::uint32_t v : rig.marker_vertices()) targets.push_back(rig.mesh.positions[v] + Vec3f(0.1f, 0, 0));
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

namespace boneless::solver {
namespace {

TEST(RigFileImage, EmbeddedImageBytesRoundTripAndAreDeterministic) {
  const Rig rig = small_rig_with_image();
  const std::string bytes = serialize_rig(rig);
  EXPECT_EQ(bytes, serialize_rig(small_rig_with_image()));
  EXPECT_EQ(read_u32(bytes, 8), kRigFileVersion);
  const Rig loaded = parse_rig(bytes, "img.rig");
  EXPECT_EQ(loaded.mesh.base_color_image, rig.mesh.base_color_image);
  EXPECT_EQ(loaded.mesh.base_color_texture, "embedded:0");
  EXPECT_EQ(loaded.mesh.uvs, rig.mesh.uvs);
  EXPECT_EQ(serialize_rig(loaded), bytes);
  // The image adds its bytes (and the longer texture reference), nothing else.
  EXPECT_EQ(bytes.size(), serialize_rig(small_rig()).size() + rig.mesh.base_color_image.size() +
                              std::string("embedded:0").size());
  // No image: an empty IMAG section, and a loaded mesh without bytes.
  EXPECT_TRUE(parse_rig(serialize_rig(small_rig()), "plain.rig").mesh.base_color_image.empty());
}

TEST(RigFileImage, EveryTruncationAndByteFlipIsAClearError) {
  const std::string bytes = serialize_rig(small_rig_with_image());
  const std::size_t image_at = section_at(bytes, 4);
  ASSERT_EQ(bytes.substr(image_at, 4), "IMAG");
  for (std::size_t n = image_at - 1; n < bytes.size(); ++n) {
    try {
      parse_rig(std::string_view(bytes).substr(0, n), "img.rig");
      ADD_FAILURE() << "truncation to " << n << " bytes was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "img.rig");
      EXPECT_FALSE(e.where().empty()) << e.what();
    }
  }
  for (std::size_t i = image_at; i < bytes.size(); ++i) {
    std::string bad = bytes;
    bad[i] = char(std::uint8_t(bad[i]) ^ 0x04);
    EXPECT_THROW(parse_rig(bad, "img.rig"), InputError) << "flip at byte " << i;
  }
}

TEST(RigFileImage, BadImageSectionWithValidChecksumsNamesTheByte) {
  const Rig rig = small_rig_with_image();
  const std::string bytes = serialize_rig(rig);
  const std::size_t payload_at = section_at(bytes, 4) + 16;
  const std::string image(rig.mesh.base_color_image.begin(), rig.mesh.base_color_image.end());
  auto count = [](std::uint32_t n) { return std::string(reinterpret_cast<const char*>(&n), 4); };
  auto expect_error = [&](const std::string& payload, const std::string& where, const std::string& words) {
    try {
      parse_rig(with_payload(bytes, 4, payload), "img.rig");
      ADD_FAILURE() << "accepted: " << words;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "img.rig");
      EXPECT_EQ(e.where(), where) << e.what();
      EXPECT_NE(e.reason().find(words), std::string::npos) << e.what();
    }
  };
  ASSERT_NO_THROW(parse_rig(with_payload(bytes, 4, count(std::uint32_t(image.size())) + image), "img.rig"));
  // A count larger than what follows (up to 4 GiB): truncated, located after the count.
  expect_error(count(std::uint32_t(image.size() + 1)) + image, at_byte(payload_at + 4), "truncated embedded image");
  expect_error(count(0xffffffffu) + image, at_byte(payload_at + 4), "truncated embedded image");
  expect_error(count(std::uint32_t(image.size() - 1)) + image, at_byte(payload_at + 4 + image.size() - 1),
               "trailing bytes");
  expect_error(std::string("\x01\x00", 2), at_byte(payload_at), "truncated embedded image size");
  // Image bytes without a texture reference in the mesh.
  Rig orphan = small_rig_with_image();
  orphan.mesh.base_color_texture.clear();
  EXPECT_THROW(parse_rig(serialize_rig(orphan), "img.rig"), InputError);
}

TEST(RigFileImage, ReadsVersionOneAndAsksToRebakeUnknownVersions) {
  // A version-1 file: the same bytes without the IMAG section.
  const std::string v2 = serialize_rig(small_rig());
  std::string v1 = v2.substr(0, section_at(v2, 4));
  write_u32(v1, 8, 1);
  write_u32(v1, 12, 4);
  const std::uint64_t total = v1.size();
  std::memcpy(v1.data() + 16, &total, 8);
  write_u32(v1, 24, crc32(std::string_view(v1).substr(0, 24)));
  const Rig old = parse_rig(v1, "v1.rig");
  EXPECT_TRUE(old.mesh.base_color_image.empty());
  EXPECT_EQ(serialize_rig(old), v2) << "a version-1 rig re-saves as the same rig in version 2";
  // A version-1 header over five sections, and a version from the future.
  std::string wrong = v2;
  write_u32(wrong, 8, 1);
  write_u32(wrong, 24, crc32(std::string_view(wrong).substr(0, 24)));
  EXPECT_THROW(parse_rig(wrong, "x.rig"), InputError);
  std::string future = v2;
  write_u32(future, 8, kRigFileVersion + 1);
  write_u32(future, 24, crc32(std::string_view(future).substr(0, 24)));
  try {
    parse_rig(future, "future.rig");
    ADD_FAILURE() << "future version accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), at_byte(8));
    EXPECT_NE(e.reason().find("re-bake"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace boneless::solver
