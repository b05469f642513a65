// Every truncation and a set of byte corruptions of small C3D and BVH files: each either fails
// with an InputError naming the file (and a byte / line / frame), or reads a prefix of the
// original frames. Never a crash or a hang (run under -DBONELESS_SANITIZE=ON as well).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/error.h"
#include "mocap_io/bvh_reader.h"
#include "mocap_io/c3d_reader.h"
#include "mocap_io/c3d_writer.h"
#include "support/test_data.h"
#include "test_util.h"

namespace boneless::mocap {
namespace {

std::vector<std::uint8_t> small_c3d(C3dProcessor proc, C3dStorage storage) {
  C3dWriteSpec s;
  s.processor = proc;
  s.storage = storage;
  s.labels = test_util::make_labels(4);
  s.analog_channels = 2;
  s.analog_samples_per_frame = 2;
  s.events = {{"A", "", 0.5, true}, {"B", "Left", 1.0, false}};
  return write_c3d_bytes(s, 3, test_util::generated_source(s));
}

bool names_place(const InputError& e, const std::string& file) {
  const std::string w = e.where();
  return e.file() == file && (w.find("byte") != std::string::npos || w.find("line") != std::string::npos ||
                              w.find("frame") != std::string::npos);
}

// Opens and reads every frame; returns the frames read, or -1 after a clean InputError.
std::int64_t read_all_c3d(const std::vector<std::uint8_t>& bytes, std::vector<C3dFrame>* frames = nullptr) {
  try {
    C3dReader r(memory_source(bytes, "t.c3d"));
    C3dFrame f;
    for (std::int64_t k = 0; k < r.info().frames; ++k) {
      r.read_frame(k, f);
      if (frames) frames->push_back(f);
    }
    return r.info().frames;
  } catch (const InputError& e) {
    EXPECT_TRUE(names_place(e, "t.c3d")) << e.what();
    return -1;
  }
}

void c3d_truncations(const std::vector<std::uint8_t>& full) {
  std::vector<C3dFrame> original;
  const std::int64_t n = read_all_c3d(full, &original);
  ASSERT_GT(n, 0);
  std::int64_t prefixes = 0;
  for (std::size_t len = 0; len < full.size(); ++len) {
    std::vector<std::uint8_t> cut(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(len));
    std::vector<C3dFrame> got;
    const std::int64_t k = read_all_c3d(cut, &got);
    if (k < 0) continue;
    ++prefixes;
    ASSERT_LE(k, n) << "length " << len;
    for (std::int64_t f = 0; f < k; ++f) {
      ASSERT_EQ(got[static_cast<std::size_t>(f)].valid, original[static_cast<std::size_t>(f)].valid) << "length " << len;
      ASSERT_EQ(got[static_cast<std::size_t>(f)].xyz, original[static_cast<std::size_t>(f)].xyz) << "length " << len;
    }
  }
  if (n > 1) {
    EXPECT_GT(prefixes, 0);  // a one-frame file has no shorter prefix
  }
}

void c3d_corruptions(const std::vector<std::uint8_t>& full) {
  const std::uint8_t values[] = {0x00, 0xff, 0x80, 0x7f, 0x01};
  for (std::size_t at = 0; at < full.size(); ++at)
    for (std::uint8_t v : values) {
      auto bad = full;
      bad[at] = v;
      (void)read_all_c3d(bad);
      bad[at] = static_cast<std::uint8_t>(full[at] ^ 0x40);
      (void)read_all_c3d(bad);
    }
}

TEST(C3dRobustness, EveryTruncationOfGeneratedFiles) {
  for (auto proc : {C3dProcessor::kIntel, C3dProcessor::kDec, C3dProcessor::kMips})
    for (auto storage : {C3dStorage::kInteger, C3dStorage::kFloat}) {
      SCOPED_TRACE(std::string(to_string(proc)) + " " + to_string(storage));
      c3d_truncations(small_c3d(proc, storage));
    }
}

TEST(C3dRobustness, ByteCorruptionsOfGeneratedFiles) {
  c3d_corruptions(small_c3d(C3dProcessor::kIntel, C3dStorage::kInteger));
  c3d_corruptions(small_c3d(C3dProcessor::kDec, C3dStorage::kFloat));
}

TEST(C3dRobustness, TruncationsAndCorruptionsOfMyCube) {
  BONELESS_REQUIRE_DATA("c3d/btkdata/MyCube.c3d");
  std::ifstream in(test::data_file("c3d/btkdata/MyCube.c3d"), std::ios::binary);
  const std::vector<std::uint8_t> full((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_EQ(full.size(), 1760u);
  c3d_truncations(full);
  c3d_corruptions(full);
}

std::string small_bvh() {
  return "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 1 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
         "  JOINT Spine\n  {\n    OFFSET 0 2 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n    End Site\n    {\n"
         "      OFFSET 0 1 0\n    }\n  }\n}\nMOTION\nFrames: 3\nFrame Time: 0.0333333\n"
         "1.5 2.25 -3 10 20 30 -5.5 6.125 7\n0.5 1e-1 3 -10 0 30 5 6 -7.75\n2 2 2 45 45 45 1 2 3\n";
}

// Opens and reads every row; returns the rows, or nullopt after a clean InputError.
std::optional<std::vector<std::vector<double>>> read_all_bvh(const std::string& text) {
  try {
    BvhReader r(memory_source(std::vector<std::uint8_t>(text.begin(), text.end()), "t.bvh"));
    std::vector<std::vector<double>> rows;
    std::vector<double> v;
    for (std::int64_t k = 0; k < r.info().frames; ++k) {
      r.read_channels(k, v);
      rows.push_back(v);
    }
    return rows;
  } catch (const InputError& e) {
    EXPECT_TRUE(names_place(e, "t.bvh")) << e.what();
    EXPECT_NE(std::string(e.where()).find("line"), std::string::npos) << e.what();
    return std::nullopt;
  }
}

TEST(BvhRobustness, EveryTruncation) {
  const std::string full = small_bvh();
  const auto original = read_all_bvh(full);
  ASSERT_TRUE(original && original->size() == 3u);
  int prefixes = 0;
  for (std::size_t len = 0; len < full.size(); ++len) {
    const std::string cut = full.substr(0, len);
    const auto rows = read_all_bvh(cut);
    if (!rows) continue;
    ++prefixes;
    ASSERT_LE(rows->size(), original->size()) << "length " << len;
    // Complete rows read as in the original; the last row may have been cut inside its last
    // number (documented in bvh_reader.h).
    const bool cut_in_row = !cut.empty() && cut.back() != '\n';
    for (std::size_t f = 0; f < rows->size(); ++f)
      if (!(cut_in_row && f + 1 == rows->size())) { ASSERT_EQ((*rows)[f], (*original)[f]) << "length " << len; }
  }
  EXPECT_GT(prefixes, 2);
}

TEST(BvhRobustness, ByteCorruptions) {
  const std::string full = small_bvh();
  const char values[] = {'x', '{', '}', '\n', '\0', '-', ' ', '9', ':', '\r', '\xff', 'e'};
  for (std::size_t at = 0; at < full.size(); ++at)
    for (char v : values) {
      std::string bad = full;
      bad[at] = v;
      (void)read_all_bvh(bad);
    }
}

}  // namespace
}  // namespace boneless::mocap
