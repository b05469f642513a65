// Every staged C3D file against MANIFEST.md, and the c3d.org sample_01 format matrix decoded to
// the same points (Intel / MIPS / DEC x integer / float).
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>

#include "core/error.h"
#include "mocap_io/c3d_reader.h"
#include "mocap_io/c3d_stream.h"
#include "mocap_io/inspect.h"
#include "support/test_data.h"

namespace boneless::mocap {
namespace {

struct ManifestRow {
  const char* path;
  const char* processor;
  const char* storage;
  std::uint32_t points;
  std::int64_t first_frame, frames;
  double rate, scale;
  const char* units;
  std::uint32_t analog_channels;
  std::size_t events;
  std::int64_t invalid;  // samples with residual < 0
  const char* first_label;
};

// Copied from ../shared/data/MANIFEST.md ("measured" lines). Units as the reader returns them
// (trailing NULs and blanks removed: newwalk/MACsample "mm\0\0" -> "mm"; FP1.C3D states "mete").
// Events: header events plus EVENT:USED. bad_parameter_section.c3d states EVENT:USED = 6, but its
// EVENT:TIMES lies after the damaged record, so only the 7 header events can be read.
const ManifestRow kManifest[] = {
    {"c3d/btkdata/FunctionalWalk.c3d", "Intel", "float", 146, 480, 438, 120, 0.179997, "mm", 36, 11, 16671, "LFHD"},
    {"c3d/btkdata/MyCube.c3d", "Intel", "float", 14, 1, 1, 50, 0.013498, "mm", 0, 0, 0, "PBLeiden01_1"},
    {"c3d/btkdata/PiG_Calibration-FlatFoot-One.c3d", "Intel", "float", 138, 140, 1, 100, 0.01, "mm", 38, 0, 0, "LFHD"},
    {"c3d/btkdata/PiG_Motion-FlatFoot-Full.c3d", "Intel", "float", 193, 148, 315, 100, 0.1, "mm", 38, 12, 6048, "RFHD"},
    {"c3d/btkdata/mocap36.c3d", "Intel", "float", 36, 1, 1380, 100, 1, "mm", 0, 0, 8244, "Skeleton_Hip2"},
    {"c3d/c3d.org/sample_00/Codamotion/codamotion_gaitwands_19970212.c3d", "Intel", "float", 24, 1, 512, 200, 0.1, "mm", 16, 0, 85, "L.Sac.Wand"},
    {"c3d/c3d.org/sample_00/Codamotion/codamotion_gaitwands_20150204.c3d", "Intel", "float", 23, 1, 2001, 200, 0.1, "mm", 48, 0, 12620, "L.Sac.Wand"},
    {"c3d/c3d.org/sample_00/Innovative Sports Training/Gait with EMG.c3d", "Intel", "float", 24, 1, 134, 60, 1, "m", 32, 0, 24, "ROFF"},
    {"c3d/c3d.org/sample_00/Motion Analysis Corporation/Sample_Jump2.c3d", "Intel", "float", 51, 1, 264, 120, 0.064187, "mm", 16, 4, 0, "THEA"},
    {"c3d/c3d.org/sample_00/NexGen Ergonomics/test1.c3d", "Intel", "float", 40, 1, 721, 128, 5.1e-05, "m", 0, 0, 0, "C7"},
    {"c3d/c3d.org/sample_01/Eb015pi.c3d", "Intel", "integer", 26, 1, 450, 50, 0.083333, "mm", 16, 3, 226, "RFT1"},
    {"c3d/c3d.org/sample_01/Eb015pr.c3d", "Intel", "float", 26, 1, 450, 50, 0.083333, "mm", 16, 3, 226, "RFT1"},
    {"c3d/c3d.org/sample_01/Eb015si.c3d", "MIPS", "integer", 26, 1, 450, 50, 0.083333, "mm", 16, 3, 226, "RFT1"},
    {"c3d/c3d.org/sample_01/Eb015sr.c3d", "MIPS", "float", 26, 1, 450, 50, 0.083333, "mm", 16, 3, 226, "RFT1"},
    {"c3d/c3d.org/sample_01/Eb015vi.c3d", "DEC", "integer", 26, 1, 450, 50, 0.083333, "mm", 16, 3, 226, "RFT1"},
    {"c3d/c3d.org/sample_01/Eb015vr.c3d", "DEC", "float", 26, 1, 450, 50, 0.083333, "mm", 16, 3, 226, "RFT1"},
    {"c3d/c3d.org/sample_03/gait-pig-nz.c3d", "Intel", "float", 85, 300, 301, 120, 0.1, "mm", 18, 7, 0, "RKNE"},
    {"c3d/c3d.org/sample_03/gait-raw.c3d", "DEC", "integer", 27, 1, 142, 50, 0.166829, "mm", 30, 0, 2089, "SACR"},
    {"c3d/c3d.org/sample_04/sub_labels.c3d", "DEC", "integer", 114, 1, 333, 60, 0.080497, "mm", 36, 8, 19753, "Matt:C7"},
    {"c3d/c3d.org/sample_06/MACsample.c3d", "MIPS", "integer", 33, 1, 180, 60, 0.055114, "mm", 16, 0, 3565, "RSHO"},
    {"c3d/c3d.org/sample_06/newwalk.c3d", "DEC", "integer", 25, 1, 360, 60, 0.058463, "mm", 20, 0, 6270, "RWRI"},
    {"c3d/c3d.org/sample_07/16bitanalog.c3d", "Intel", "float", 27, 1, 237, 60, 0.1, "mm", 40, 0, 0, "SACR"},
    {"c3d/c3d.org/sample_08/TESTBPI.c3d", "Intel", "integer", 26, 1, 450, 50, 0.083333, "mm", 16, 3, 226, "RFT1"},
    {"c3d/c3d.org/sample_13/Dance.c3d", "Intel", "float", 40, 1, 499, 65.0533, 1, "mm", 8, 0, 0, "Channel101"},
    {"c3d/c3d.org/sample_13/Dance1.c3d", "Intel", "float", 40, 2, 498, 65.0364, 1, "mm", 8, 0, 0, "Channel101"},
    {"c3d/c3d.org/sample_15/FP1.C3D", "Intel", "float", 8, 1, 480, 60, 1, "mete", 12, 4, 0, "PT00"},
    {"c3d/c3d.org/sample_16/basketball.c3d", "Intel", "float", 22, 1, 34, 25, 1, "", 0, 0, 748, "2000"},
    {"c3d/c3d.org/sample_17/128analogchannels.c3d", "Intel", "float", 10, 1, 4038, 160, 0.1, "mm", 128, 0, 0, "*1"},
    {"c3d/c3d.org/sample_18/bad_parameter_section.c3d", "Intel", "integer", 45, 1, 332, 120, 0.088955, "mm", 32, 7, 6044, "P1"},
    {"c3d/c3d.org/sample_20/phasespace_sample.c3d", "Intel", "float", 40, 1, 701, 30, 1, "", 0, 0, 1281, ""},
    {"c3d/c3d.org/sample_23/Vicon_analysis.c3d", "Intel", "float", 89, 1, 694, 120, 0.1, "mm", 34, 17, 0, "C7"},
    {"c3d/c3d.org/sample_26/Walking_Hybrid_1_1.c3d", "Intel", "float", 25, 290, 672, 240, 0.068495, "mm", 16, 0, 0, "R_ASIS"},
    {"c3d/c3d.org/sample_28/dynamic.C3D", "Intel", "float", 34, 1, 296, 100, 1, "", 6, 0, 3572, "r should"},
    {"c3d/c3d.org/sample_28/type1.C3D", "Intel", "float", 28, 1, 296, 100, 1, "mm", 6, 0, 1796, "RASI"},
    {"c3d/c3d.org/sample_33/bigparlove.c3d", "Intel", "float", 205, 1, 323, 200, 0.01, "mm", 30, 0, 1152, "Sacr"},
    {"c3d/c3d.org/sample_34/Basketball.c3d", "Intel", "integer", 64, 1, 774, 120, 0.470196, "mm", 0, 0, 0, "pHipOrigin"},
    {"c3d/c3d.org/sample_35/Mega Electronics Isokinetic EMG Angle Torque Sample File.c3d", "Intel", "float", 0, 1, 29, 1, 1, "", 4, 0, 0, nullptr},
    {"c3d/c3d.org/sample_37/ART-Human_tools_integer_6dofLimbs.c3d", "Intel", "integer", 37, 1, 1162, 60, 0.048, "mm", 0, 0, 0, "Human3:PELV"},
    {"c3d/cmu/85_02.c3d", "Intel", "float", 41, 1, 810, 120, 0.05, "mm", 0, 0, 0, "Male:LFWT"},
};

void PrintTo(const ManifestRow& r, std::ostream* os) { *os << r.path; }

class ManifestTest : public ::testing::TestWithParam<ManifestRow> {};

TEST_P(ManifestTest, OpensAndAgreesWithManifest) {
  const ManifestRow& m = GetParam();
  BONELESS_REQUIRE_DATA(m.path);
  C3dReader r(test::data_file(m.path));
  const C3dInfo& I = r.info();
  EXPECT_STREQ(to_string(I.processor), m.processor);
  EXPECT_STREQ(to_string(I.storage), m.storage);
  EXPECT_EQ(I.points, m.points);
  EXPECT_EQ(I.first_frame, m.first_frame);
  EXPECT_EQ(I.frames, m.frames);
  EXPECT_EQ(I.stated_frames, m.frames);
  EXPECT_NEAR(I.rate, m.rate, 1e-4 * m.rate);
  EXPECT_NEAR(I.scale, m.scale, 2e-3 * m.scale);
  EXPECT_EQ(I.units, m.units);
  EXPECT_EQ(I.analog_channels, m.analog_channels);
  EXPECT_EQ(I.events.size(), m.events);
  ASSERT_EQ(I.labels.size(), m.points);
  if (m.first_label) { EXPECT_EQ(I.labels[0], m.first_label); }
  if (I.analog_channels > 0) {
    EXPECT_GT(I.analog_rate, 0.0);
    EXPECT_EQ(I.analog_words_per_frame, I.analog_channels * I.analog_samples_per_frame);
  }
  std::int64_t invalid = 0;
  C3dFrame f;
  for (std::int64_t k = 0; k < I.frames; ++k) {
    r.read_frame(k, f);
    ASSERT_EQ(f.xyz.size(), m.points);
    ASSERT_EQ(f.analog_raw.size(), I.analog_words_per_frame);
    for (std::size_t p = 0; p < f.valid.size(); ++p) {
      invalid += f.valid[p] ? 0 : 1;
      if (f.valid[p]) { ASSERT_TRUE(f.xyz[p].allFinite()); }
    }
  }
  EXPECT_EQ(invalid, m.invalid);
  // The inspect summary agrees and serialises (labels with odd bytes stay valid JSON).
  const auto j = inspect_json(test::data_file(m.path), I.frames > 0 ? "0:1" : "");
  EXPECT_EQ(j["frames"], m.frames);
  EXPECT_EQ(j["gaps"]["invalid_samples"], m.invalid);
  EXPECT_FALSE(j.dump().empty());
  EXPECT_FALSE(inspect_text(test::data_file(m.path)).empty());
  // Reading past the end is a clean error naming the frame.
  try {
    r.read_frame(I.frames, f);
    ADD_FAILURE() << "no error past the last frame";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frame"), std::string::npos);
  }
}

INSTANTIATE_TEST_SUITE_P(Staged, ManifestTest, ::testing::ValuesIn(kManifest), [](const auto& info) {
  std::string n = info.param.path;
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
});

const char* kMatrix[] = {"Eb015pi", "Eb015pr", "Eb015si", "Eb015sr", "Eb015vi", "Eb015vr"};

TEST(C3dFormatMatrix, SixEncodingsDecodeToTheSamePoints) {
  BONELESS_REQUIRE_DATA("c3d/c3d.org/sample_01/Eb015pi.c3d");
  C3dReader ref(test::data_file("c3d/c3d.org/sample_01/Eb015pi.c3d"));
  const double step = ref.info().scale;
  for (const char* name : kMatrix) {
    SCOPED_TRACE(name);
    C3dReader r(test::data_file(std::string("c3d/c3d.org/sample_01/") + name + ".c3d"));
    ASSERT_EQ(r.info().frames, ref.info().frames);
    ASSERT_EQ(r.info().labels, ref.info().labels);
    C3dFrame a, b;
    double worst = 0;
    for (std::int64_t k = 0; k < r.info().frames; ++k) {
      ref.read_frame(k, a);
      r.read_frame(k, b);
      ASSERT_EQ(a.valid, b.valid) << "frame " << k;
      for (std::size_t p = 0; p < a.xyz.size(); ++p)
        if (a.valid[p]) worst = std::max<double>(worst, (a.xyz[p] - b.xyz[p]).cwiseAbs().maxCoeff());
      for (std::size_t s = 0; s < a.analog_raw.size(); ++s) ASSERT_NEAR(a.analog_raw[s], b.analog_raw[s], 0.5) << "frame " << k;
    }
    EXPECT_LE(worst, step) << "points differ by more than one integer scale step";
  }
}

TEST(C3dFormatMatrix, ManifestCrossCheckValues) {
  BONELESS_REQUIRE_DATA("c3d/c3d.org/sample_01/Eb015pi.c3d");
  const double expected[3][3] = {{250.83, 225.83, 36.17}, {215.92, 215.58, 87.50}, {244.83, 159.58, 36.67}};
  for (const char* name : kMatrix) {
    SCOPED_TRACE(name);
    C3dReader r(test::data_file(std::string("c3d/c3d.org/sample_01/") + name + ".c3d"));
    C3dFrame f;
    r.read_frame(10, f);
    for (int p = 0; p < 3; ++p) {
      ASSERT_TRUE(f.valid[static_cast<std::size_t>(p)]);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(f.xyz[static_cast<std::size_t>(p)][c], expected[p][c], 0.006);
    }
    EXPECT_EQ(f.analog_raw[0], 2111.0f);
    EXPECT_EQ(r.info().analog_channels, 16u);
    EXPECT_EQ(r.info().analog_samples_per_frame, 4u);
    EXPECT_DOUBLE_EQ(r.info().analog_rate, 200.0);
    ASSERT_EQ(r.info().events.size(), 3u);
    const char* labels[] = {"RIC", "RHS", "RTO"};
    const double times[] = {2.72, 5.40, 7.32};
    for (int e = 0; e < 3; ++e) {
      EXPECT_EQ(r.info().events[static_cast<std::size_t>(e)].label, labels[e]);
      EXPECT_NEAR(r.info().events[static_cast<std::size_t>(e)].time, times[e], 1e-4);
      EXPECT_TRUE(r.info().events[static_cast<std::size_t>(e)].from_header);
    }
  }
}

TEST(C3dQuirks, RelocatedBlocksDecodeLikeTheOriginal) {
  BONELESS_REQUIRE_DATA("c3d/c3d.org/sample_08/TESTBPI.c3d");
  C3dReader a(test::data_file("c3d/c3d.org/sample_01/Eb015pi.c3d")), b(test::data_file("c3d/c3d.org/sample_08/TESTBPI.c3d"));
  EXPECT_NE(a.info().parameter_start, b.info().parameter_start);
  C3dFrame fa, fb;
  for (std::int64_t k = 0; k < a.info().frames; k += 7) {
    a.read_frame(k, fa);
    b.read_frame(k, fb);
    ASSERT_EQ(fa.valid, fb.valid);
    for (std::size_t p = 0; p < fa.xyz.size(); ++p) ASSERT_EQ(fa.xyz[p], fb.xyz[p]);
  }
}

TEST(C3dQuirks, DamagedParameterSectionYieldsPointsWithWarning) {
  BONELESS_REQUIRE_DATA("c3d/c3d.org/sample_18/bad_parameter_section.c3d");
  C3dReader r(test::data_file("c3d/c3d.org/sample_18/bad_parameter_section.c3d"));
  bool warned = false;
  for (const auto& w : r.info().warnings) warned |= w.find("damaged parameter section") != std::string::npos;
  EXPECT_TRUE(warned);
  EXPECT_EQ(r.info().labels[0], "P1");
  C3dFrame f;
  r.read_frame(100, f);
  std::size_t valid = 0;
  for (std::size_t p = 0; p < f.xyz.size(); ++p)
    if (f.valid[p]) {
      ++valid;
      EXPECT_LT(f.xyz[p].norm(), 1e4f);  // plausible mm coordinates
    }
  EXPECT_GT(valid, 0u);
}

TEST(C3dQuirks, StaleParameterScaleLosesToHeader) {
  // MACsample.c3d: POINT:SCALE 0.0215 vs header 0.0551; the header gives a 1.4-1.6 m shoulder.
  BONELESS_REQUIRE_DATA("c3d/c3d.org/sample_06/MACsample.c3d");
  C3dReader r(test::data_file("c3d/c3d.org/sample_06/MACsample.c3d"));
  C3dFrame f;
  r.read_frame(50, f);
  ASSERT_EQ(r.info().labels[0], "RSHO");
  ASSERT_TRUE(f.valid[0]);
  EXPECT_GT(f.xyz[0].z(), 1300.f);
  EXPECT_LT(f.xyz[0].z(), 1700.f);
}

TEST(C3dQuirks, HeaderOnlyFileAndMissingParameters) {
  BONELESS_REQUIRE_DATA("c3d/c3d.org/sample_20/phasespace_sample.c3d");
  C3dReader r(test::data_file("c3d/c3d.org/sample_20/phasespace_sample.c3d"));
  EXPECT_TRUE(r.parameters().empty());
  C3dMarkerStream s(test::data_file("c3d/c3d.org/sample_20/phasespace_sample.c3d"));
  EXPECT_EQ(s.labels()[0], "point1");
  EXPECT_EQ(s.units(), "");
  // dynamic.C3D: no POINT:RATE / DATA_START / SCALE; ANALOG:RATE missing -> point rate x samples.
  C3dReader d(test::data_file("c3d/c3d.org/sample_28/dynamic.C3D"));
  EXPECT_EQ(d.find("POINT", "RATE"), nullptr);
  EXPECT_DOUBLE_EQ(d.info().analog_rate, 100.0);
}

TEST(C3dInspect, JsonFieldsAndFrames) {
  BONELESS_REQUIRE_DATA("c3d/c3d.org/sample_01/Eb015vr.c3d");
  const auto j = inspect_json(test::data_file("c3d/c3d.org/sample_01/Eb015vr.c3d"), "10:12");
  for (const char* k : {"format", "points", "labels", "rate", "first_frame", "frames", "units", "analog_channels", "analog_rate", "events",
                        "joints", "frame_time", "data"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["format"], "c3d");
  EXPECT_EQ(j["frames"], 450);
  EXPECT_EQ(j["analog_rate"], 200.0);
  EXPECT_EQ(j["gaps"]["invalid_samples"], 226);
  ASSERT_EQ(j["data"].size(), 2u);
  EXPECT_EQ(j["data"][0]["index"], 10);
  EXPECT_NEAR(j["data"][0]["xyz"][0][0].get<double>(), 250.83, 0.006);
}

}  // namespace
}  // namespace boneless::mocap
