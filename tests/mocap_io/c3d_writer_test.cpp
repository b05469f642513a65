// C3D writer + reader round trips: every processor x storage, the reader's quirk paths, and a
// clip with more than 65535 frames and more than 255 points; and the writer's bytes decoded from
// the specification alone, without our reader.
#include <gtest/gtest.h>

#include <cstring>

#include "core/error.h"
#include "mocap_io/c3d_reader.h"
#include "mocap_io/c3d_writer.h"
#include "test_util.h"

namespace boneless::mocap {
namespace {

using test_util::generated_source;
using test_util::invalid_at;
using test_util::make_labels;
using test_util::point_at;

void expect_round_trip(const C3dWriteSpec& spec, std::int64_t frames, C3dReader& r, std::int64_t step = 1) {
  const C3dInfo& I = r.info();
  ASSERT_EQ(I.processor, spec.processor);
  ASSERT_EQ(I.storage, spec.storage);
  ASSERT_EQ(I.points, spec.labels.size());
  ASSERT_EQ(I.labels, spec.labels);
  ASSERT_EQ(I.frames, frames);
  ASSERT_EQ(I.stated_frames, frames);
  EXPECT_EQ(I.first_frame, spec.first_frame);
  EXPECT_NEAR(I.rate, spec.rate, 1e-4);
  EXPECT_EQ(I.units, spec.units);
  EXPECT_EQ(I.analog_channels, spec.analog_channels);
  EXPECT_EQ(I.analog_samples_per_frame, spec.analog_channels ? spec.analog_samples_per_frame : 0);
  // Integer storage rounds to the scale step; float storage (and DEC floats) to float precision.
  const float tol = spec.storage == C3dStorage::kInteger ? static_cast<float>(spec.scale) * 0.5f + 2e-4f : 1e-3f;
  C3dFrame f;
  for (std::int64_t k = 0; k < frames; k += step) {
    r.read_frame(k, f);
    for (std::size_t p = 0; p < f.xyz.size(); ++p) {
      ASSERT_EQ(f.valid[p] != 0, !invalid_at(k, p)) << "frame " << k << " point " << p;
      if (f.valid[p]) { ASSERT_LE((f.xyz[p] - point_at(k, p)).cwiseAbs().maxCoeff(), tol) << "frame " << k << " point " << p; }
    }
    for (std::size_t a = 0; a < f.analog_raw.size(); ++a)
      ASSERT_EQ(f.analog_raw[a], static_cast<float>((k % 1000) + static_cast<std::int64_t>(a)));
  }
}

TEST(C3dWriter, EveryProcessorAndStorageRoundTrips) {
  for (auto proc : {C3dProcessor::kIntel, C3dProcessor::kDec, C3dProcessor::kMips})
    for (auto storage : {C3dStorage::kInteger, C3dStorage::kFloat}) {
      SCOPED_TRACE(std::string(to_string(proc)) + " " + to_string(storage));
      C3dWriteSpec s;
      s.processor = proc;
      s.storage = storage;
      s.scale = 0.05;
      s.rate = 120;
      s.first_frame = 17;
      s.labels = make_labels(12);
      s.analog_channels = 3;
      s.analog_samples_per_frame = 4;
      s.analog_scale = {0.5, 2.0, -1.0};
      s.analog_offset = {10, 0, -3};
      s.events = {{"RHS", "", 1.25, true}, {"Foot Strike", "Left", 75.5, false}};
      const auto bytes = write_c3d_bytes(s, 40, generated_source(s));
      C3dReader r(memory_source(bytes));
      expect_round_trip(s, 40, r);
      EXPECT_TRUE(r.info().warnings.empty()) << r.info().warnings.front();
      EXPECT_NEAR(r.info().analog_rate, 480.0, 1e-3);
      EXPECT_DOUBLE_EQ(r.analog_value(0, 14.0f), 2.0);
      EXPECT_DOUBLE_EQ(r.analog_value(2, 0.0f), -3.0);
      ASSERT_EQ(r.info().events.size(), 2u);
      EXPECT_EQ(r.info().events[0].label, "RHS");
      EXPECT_NEAR(r.info().events[0].time, 1.25, 1e-6);
      EXPECT_EQ(r.info().events[1].label, "Foot Strike");
      EXPECT_EQ(r.info().events[1].context, "Left");
      EXPECT_NEAR(r.info().events[1].time, 75.5, 1e-4);
    }
}

TEST(C3dWriter, QuirksTheReaderMustHandle) {
  C3dWriteSpec s;
  s.labels = make_labels(5);
  s.parameter_block = 5;              // header pointer moves the parameter block
  s.header_data_start_zero = true;    // DATA_START only in the parameters
  s.locked_names = true;              // negative name lengths
  s.empty_parameter_name = true;      // a group and a parameter with empty names
  s.write_units = false;              // POINT:UNITS missing
  s.write_rate_parameter = false;     // POINT:RATE missing: the header rate is used
  s.rate = 60;
  const auto bytes = write_c3d_bytes(s, 30, generated_source(s));
  C3dReader r(memory_source(bytes));
  EXPECT_EQ(r.info().parameter_start, 4u * 512u);
  s.units = "";
  expect_round_trip(s, 30, r);
  const C3dParameter* used = r.find("point", "used");
  ASSERT_NE(used, nullptr);
  EXPECT_TRUE(used->locked);
  EXPECT_NE(r.find("", ""), nullptr);
}

TEST(C3dWriter, LongFrameCountsInEachConvention) {
  for (auto lf : {C3dLongFrames::kActualFields, C3dLongFrames::kPointFramesFloat, C3dLongFrames::kLongFrames}) {
    SCOPED_TRACE(static_cast<int>(lf));
    C3dWriteSpec s;
    s.storage = C3dStorage::kInteger;
    s.labels = make_labels(1);
    s.long_frames = lf;
    const std::int64_t frames = 65540;
    const auto bytes = write_c3d_bytes(s, frames, generated_source(s));
    C3dReader r(memory_source(bytes));
    expect_round_trip(s, frames, r, 997);
    C3dFrame f;
    r.read_frame(frames - 1, f);
    EXPECT_EQ(f.valid[0] != 0, !invalid_at(frames - 1, 0));
  }
}

TEST(C3dWriter, MoreThan65535FramesAndMoreThan255Points) {
  test_util::TempDir dir;
  C3dWriteSpec s;
  s.storage = C3dStorage::kInteger;
  s.scale = 0.1;
  s.first_frame = 1;
  s.labels = make_labels(300);  // LABELS + LABELS2
  const std::int64_t frames = 65600;
  write_c3d(dir / "long.c3d", s, frames, generated_source(s));
  C3dReader r(dir / "long.c3d");
  ASSERT_NE(r.find("POINT", "LABELS2"), nullptr);
  EXPECT_NE(r.find("TRIAL", "ACTUAL_END_FIELD"), nullptr);
  expect_round_trip(s, frames, r, 61);
  // The frames around the 16-bit boundary and the very last.
  C3dFrame f;
  for (std::int64_t k : {std::int64_t{65534}, std::int64_t{65535}, std::int64_t{65536}, frames - 1}) {
    r.read_frame(k, f);
    for (std::size_t p = 0; p < 300; p += 37)
      if (f.valid[p]) { EXPECT_LE((f.xyz[p] - point_at(k, p)).cwiseAbs().maxCoeff(), 0.0502f); }
  }
}

TEST(C3dWriter, RejectsWhatC3dCannotHold) {
  C3dWriteSpec s;
  s.labels = make_labels(65536);
  EXPECT_THROW(write_c3d_bytes(s, 1, [](std::int64_t, C3dFrame&) {}), InputError);
}

TEST(C3dWriter, FailedWriteLeavesExistingFileUntouched) {
  test_util::TempDir dir;
  const auto path = dir / "keep.c3d";
  C3dWriteSpec s;
  s.labels = make_labels(2);
  write_c3d(path, s, 3, generated_source(s));
  const auto size = std::filesystem::file_size(path);
  EXPECT_THROW(write_c3d(path, s, 10, [](std::int64_t k, C3dFrame&) {
                 if (k == 5) throw InputError("gen", "frame 5", "source failed");
               }),
               InputError);
  EXPECT_EQ(std::filesystem::file_size(path), size);
  C3dReader r(path);
  EXPECT_EQ(r.info().frames, 3);
}

// The writer's bytes decoded here from the C3D specification alone (Motion Lab Systems, "The
// C3D File Format User Guide"), without C3dReader: header words (1-based, 16-bit little-endian
// for Intel): 1 = parameter block | 0x50 << 8, 2 = points, 3 = analog words per frame,
// 4 / 5 = first / last frame, 7-8 = scale (float; negative: float storage), 9 = DATA_START
// block, 11-12 = rate (float). Parameter section, first block: byte 3 = block count, byte 4 =
// processor (84 Intel). Then records: name length (signed), group id (negative: a group), name,
// offset to the next record (u16), and for parameters type (-1 char), dimension count,
// dimensions, data. Point data at (DATA_START - 1) * 512: per frame and point x, y, z and a
// residual word, as floats (float storage) or int16 times |scale| (integer storage); a negative
// residual marks an invalid point.
struct RawC3d {
  const std::vector<std::uint8_t>& b;
  std::uint16_t u16(std::size_t at) const { return std::uint16_t(b.at(at) | (b.at(at + 1) << 8)); }
  std::int16_t i16(std::size_t at) const { return std::int16_t(u16(at)); }
  float f32(std::size_t at) const {
    const std::uint32_t u = std::uint32_t(b.at(at)) | std::uint32_t(b.at(at + 1)) << 8 | std::uint32_t(b.at(at + 2)) << 16 |
                            std::uint32_t(b.at(at + 3)) << 24;
    float f;
    std::memcpy(&f, &u, 4);
    return f;
  }
  std::uint16_t word(int w) const { return u16(std::size_t(2 * (w - 1))); }  // header word, 1-based
  // POINT:LABELS, read from the parameter records.
  std::vector<std::string> point_labels() const {
    std::size_t at = std::size_t(b.at(0) - 1) * 512 + 4;
    std::int8_t point_group = 0;
    std::vector<std::pair<std::size_t, std::int8_t>> params;  // record start, group id
    for (;;) {
      const int len = std::abs(std::int8_t(b.at(at)));
      const std::int8_t id = std::int8_t(b.at(at + 1));
      if (len == 0) break;
      const std::string name(b.begin() + long(at + 2), b.begin() + long(at + 2 + std::size_t(len)));
      if (id < 0 && name == "POINT") point_group = std::int8_t(-id);
      if (id > 0 && name == "LABELS") params.push_back({at, id});
      const std::uint16_t next = u16(at + 2 + std::size_t(len));
      if (next == 0) break;
      at += 2 + std::size_t(len) + next;
    }
    for (const auto& [start, id] : params) {
      if (id != point_group) continue;
      const std::size_t len = std::size_t(std::abs(std::int8_t(b.at(start))));
      std::size_t p = start + 2 + len + 2;
      EXPECT_EQ(std::int8_t(b.at(p)), -1) << "LABELS is a char array";
      const int dims = b.at(p + 1);
      EXPECT_EQ(dims, 2);
      const std::size_t width = b.at(p + 2), count = b.at(p + 3);
      p += 2 + std::size_t(dims);
      std::vector<std::string> out;
      for (std::size_t k = 0; k < count; ++k) {
        std::string s(b.begin() + long(p + k * width), b.begin() + long(p + (k + 1) * width));
        s.erase(s.find_last_not_of(std::string(" \0", 2)) + 1);
        out.push_back(s);
      }
      return out;
    }
    return {};
  }
};

TEST(C3dWriter, BytesFollowTheSpecificationWithoutOurReader) {
  for (auto storage : {C3dStorage::kFloat, C3dStorage::kInteger}) {
    SCOPED_TRACE(to_string(storage));
    C3dWriteSpec s;
    s.storage = storage;
    s.scale = 0.05;
    s.rate = 120;
    s.first_frame = 17;
    s.labels = {"LFHD", "RFHD", "C7", "T10", "STRN"};
    const std::int64_t frames = 9;
    const auto bytes = write_c3d_bytes(s, frames, generated_source(s));
    const RawC3d c{bytes};
    EXPECT_EQ(c.word(1) >> 8, 0x50);
    EXPECT_EQ(c.word(1) & 0xff, 2);  // parameter block
    EXPECT_EQ(c.word(2), 5);
    EXPECT_EQ(c.word(3), 0);
    EXPECT_EQ(c.word(4), 17);
    EXPECT_EQ(c.word(5), 17 + frames - 1);
    const float scale = c.f32(12);
    if (storage == C3dStorage::kFloat)
      EXPECT_LT(scale, 0.0f);
    else
      EXPECT_NEAR(scale, 0.05f, 1e-7f);
    EXPECT_NEAR(c.f32(20), 120.0f, 1e-4f);
    EXPECT_EQ(bytes.at(512 + 3), 84);  // Intel
    EXPECT_EQ(c.point_labels(), s.labels);
    const std::size_t data = std::size_t(c.word(9) - 1) * 512;
    const std::size_t word = storage == C3dStorage::kFloat ? 4 : 2;
    ASSERT_GE(bytes.size(), data + std::size_t(frames) * 5 * 4 * word);
    for (std::int64_t k = 0; k < frames; ++k)
      for (std::size_t p = 0; p < 5; ++p) {
        const std::size_t at = data + (std::size_t(k) * 5 + p) * 4 * word;
        Vec3f xyz;
        float residual;
        if (storage == C3dStorage::kFloat) {
          for (int i = 0; i < 3; ++i) xyz[i] = c.f32(at + 4 * std::size_t(i));
          residual = c.f32(at + 12);
        } else {
          for (int i = 0; i < 3; ++i) xyz[i] = float(c.i16(at + 2 * std::size_t(i))) * std::abs(scale);
          residual = float(c.i16(at + 6));
        }
        EXPECT_EQ(residual < 0, invalid_at(k, p)) << "frame " << k << " point " << p;
        if (residual >= 0)
          EXPECT_LE((xyz - point_at(k, p)).cwiseAbs().maxCoeff(), storage == C3dStorage::kFloat ? 1e-4f : 0.0251f)
              << "frame " << k << " point " << p;
      }
  }
}

}  // namespace
}  // namespace boneless::mocap
