// C3D analog samples per frame: when the header's analog word count per frame and
// ANALOG:USED x ANALOG:RATE / POINT:RATE disagree, the reader takes the layout the data block's
// size supports (frames x (points x 4 + analog words) x word size from DATA_START) and warns;
// with the wrong layout, frame 0 reads right and every later frame reads analog words as points.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>

#include "core/error.h"
#include "mocap_io/c3d_reader.h"
#include "mocap_io/c3d_writer.h"

namespace boneless::mocap {
namespace {

constexpr int kFrames = 12, kPoints = 3, kChannels = 4, kSamples = 10;

C3dWriteSpec spec(C3dStorage storage) {
  C3dWriteSpec s;
  s.storage = storage;
  s.rate = 100;
  s.labels = {"A", "B", "C"};
  s.analog_channels = kChannels;
  s.analog_samples_per_frame = kSamples;
  return s;
}

Vec3f point(std::int64_t f, int p) { return Vec3f(10.0f * float(f) + float(p), 100.0f + float(p), -50.0f + float(f)); }

std::vector<std::uint8_t> clip(C3dStorage storage) {
  return write_c3d_bytes(spec(storage), kFrames, [](std::int64_t f, C3dFrame& out) {
    out.xyz.resize(kPoints);
    out.valid.assign(kPoints, 1);
    for (int p = 0; p < kPoints; ++p) out.xyz[std::size_t(p)] = point(f, p);
    out.analog_raw.assign(kChannels * kSamples, 0.0f);
    for (int k = 0; k < kChannels * kSamples; ++k) out.analog_raw[std::size_t(k)] = float(1000 + k + f);
  });
}

std::uint16_t header_word(const std::vector<std::uint8_t>& b, int word) {  // 1-based, Intel
  return std::uint16_t(b[std::size_t(2 * (word - 1))] | (b[std::size_t(2 * (word - 1) + 1)] << 8));
}
void set_header_word(std::vector<std::uint8_t>& b, int word, std::uint16_t v) {
  b[std::size_t(2 * (word - 1))] = std::uint8_t(v & 0xff);
  b[std::size_t(2 * (word - 1) + 1)] = std::uint8_t(v >> 8);
}

bool warns_about_analog(const C3dInfo& info) {
  return std::any_of(info.warnings.begin(), info.warnings.end(),
                     [](const std::string& w) { return w.find("analog") != std::string::npos; });
}

void expect_frames_right(C3dReader& r) {
  ASSERT_EQ(r.info().frames, kFrames);
  C3dFrame f;
  for (std::int64_t k = 0; k < kFrames; ++k) {
    r.read_frame(k, f);
    for (int p = 0; p < kPoints; ++p) EXPECT_NEAR((f.xyz[std::size_t(p)] - point(k, p)).norm(), 0.0f, 0.2f) << k;
    ASSERT_EQ(f.analog_raw.size(), std::size_t(kChannels * kSamples));
    EXPECT_EQ(f.analog_raw.back(), float(1000 + kChannels * kSamples - 1 + k));
  }
}

class C3dAnalogLayout : public ::testing::TestWithParam<C3dStorage> {};

TEST_P(C3dAnalogLayout, AConsistentFileReadsWithoutAWarning) {
  C3dReader r(memory_source(clip(GetParam()), "ok.c3d"));
  EXPECT_EQ(r.info().analog_samples_per_frame, std::uint32_t(kSamples));
  EXPECT_FALSE(warns_about_analog(r.info()));
  expect_frames_right(r);
}

TEST_P(C3dAnalogLayout, AHeaderWordCountTheDataDoesNotSupportLosesToTheRates) {
  std::vector<std::uint8_t> bytes = clip(GetParam());
  ASSERT_EQ(header_word(bytes, 3), kChannels * kSamples);
  set_header_word(bytes, 3, kChannels);   // one sample per channel per frame: wrong
  set_header_word(bytes, 10, 1);
  C3dReader r(memory_source(bytes, "bad_header.c3d"));
  EXPECT_EQ(r.info().analog_samples_per_frame, std::uint32_t(kSamples));
  EXPECT_EQ(r.info().analog_words_per_frame, std::uint32_t(kChannels * kSamples));
  EXPECT_TRUE(warns_about_analog(r.info()));
  expect_frames_right(r);
}

TEST_P(C3dAnalogLayout, ARateTheDataDoesNotSupportLosesToTheHeader) {
  std::vector<std::uint8_t> bytes = clip(GetParam());
  set_header_word(bytes, 10, 3);  // samples per frame word disagrees; word 3 still fits the data
  C3dReader r0(memory_source(bytes, "word10.c3d"));
  EXPECT_EQ(r0.info().analog_samples_per_frame, std::uint32_t(kSamples));
  expect_frames_right(r0);
}

TEST_P(C3dAnalogLayout, AHeaderThatClaimsTooManyWordsLosesToTheRates) {
  std::vector<std::uint8_t> bytes = clip(GetParam());
  set_header_word(bytes, 3, kChannels * kSamples * 2);
  C3dReader r(memory_source(bytes, "too_many.c3d"));
  EXPECT_EQ(r.info().analog_samples_per_frame, std::uint32_t(kSamples));
  EXPECT_TRUE(warns_about_analog(r.info()));
  expect_frames_right(r);
}

INSTANTIATE_TEST_SUITE_P(Storage, C3dAnalogLayout, ::testing::Values(C3dStorage::kFloat, C3dStorage::kInteger));

}  // namespace
}  // namespace boneless::mocap
