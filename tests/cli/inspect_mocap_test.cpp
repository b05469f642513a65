// `boneless inspect` for motion files (.c3d, .bvh): the built executable, stdout captured.
#include <gtest/gtest.h>

#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.h"
#include "mocap_io/c3d_writer.h"
#include "mocap_io/test_util.h"
#include "support/run_command.h"

namespace boneless {
namespace {

// Runs `boneless inspect FILE [--json] [--frames F]`; returns stdout, and the exit code in *rc.
std::string inspect(const std::filesystem::path& file, bool json, const std::string& frames, int* rc = nullptr) {
  const auto r = test::run_command(std::string(BONELESS_EXE) + " inspect " + test::quote(file) + (json ? " --json" : "") +
                                   (frames.empty() ? "" : " --frames " + test::quote(frames)));
  if (rc) *rc = r.exit_code;
  return r.out;
}

int exit_code_of(const std::filesystem::path& file, const std::string& frames) {
  int rc = -1;
  inspect(file, true, frames, &rc);
  return rc;
}

TEST(InspectMocap, C3dJsonAndText) {
  mocap::test_util::TempDir dir;
  mocap::C3dWriteSpec s;
  s.labels = {"LFHD", "RFHD", "C7"};
  s.rate = 120;
  s.first_frame = 300;
  s.analog_channels = 2;
  s.analog_samples_per_frame = 10;
  s.analog_labels = {"Fx", "Fy"};
  s.events = {{"RHS", "Right", 1.5, false}};
  const auto path = dir / "walk.c3d";
  mocap::write_c3d(path, s, 25, mocap::test_util::generated_source(s));
  int rc = -1;
  const auto j = nlohmann::json::parse(inspect(path, true, "2:5", &rc));
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(j["format"], "c3d");
  EXPECT_EQ(j["points"], 3);
  EXPECT_EQ(j["labels"], nlohmann::json({"LFHD", "RFHD", "C7"}));
  EXPECT_EQ(j["rate"], 120.0);
  EXPECT_EQ(j["first_frame"], 300);
  EXPECT_EQ(j["frames"], 25);
  EXPECT_EQ(j["units"], "mm");
  EXPECT_EQ(j["analog_channels"], 2);
  EXPECT_EQ(j["analog_rate"], 1200.0);
  ASSERT_EQ(j["events"].size(), 1u);
  EXPECT_EQ(j["events"][0]["label"], "RHS");
  EXPECT_TRUE(j["joints"].is_null());
  ASSERT_EQ(j["data"].size(), 3u);
  for (int i = 0; i < 3; ++i) {
    const auto& d = j["data"][static_cast<std::size_t>(i)];
    EXPECT_EQ(d["index"], 2 + i);
    for (std::size_t p = 0; p < 3; ++p) {
      if (mocap::test_util::invalid_at(2 + i, p)) {
        EXPECT_TRUE(d["xyz"][p].is_null());
      } else {
        const Vec3f e = mocap::test_util::point_at(2 + i, p);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(d["xyz"][p][static_cast<std::size_t>(c)].get<double>(), e[c], 1e-3);
      }
    }
  }
  const std::string text = inspect(path, false, "");
  EXPECT_NE(text.find("points: 3"), std::string::npos) << text;
  EXPECT_NE(text.find("120 Hz"), std::string::npos);
  EXPECT_NE(text.find("2 channels @ 1200 Hz"), std::string::npos);
  EXPECT_NE(text.find("RHS"), std::string::npos);
  EXPECT_NE(text.find("gaps:"), std::string::npos);
  // Bad ranges and files are one-line errors, exit 2.
  EXPECT_EQ(exit_code_of(path, "5:2"), 2);
  EXPECT_EQ(exit_code_of(path, "0:26"), 2);
  EXPECT_EQ(exit_code_of(path, "x"), 2);
  EXPECT_EQ(exit_code_of(dir / "none.c3d", ""), 2);
  // Without --frames, data is empty; "A:" runs to the end.
  EXPECT_TRUE(nlohmann::json::parse(inspect(path, true, ""))["data"].empty());
  EXPECT_EQ(nlohmann::json::parse(inspect(path, true, "20:"))["data"].size(), 5u);
}

TEST(InspectMocap, BvhJsonAndText) {
  mocap::test_util::TempDir dir;
  const auto path = dir / "a.bvh";
  std::ofstream(path, std::ios::binary)
      << "HIERARCHY\nROOT Hips\n{\nOFFSET 1 2 3\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\nJOINT Arm\n{\n"
         "OFFSET 0 5 0\nCHANNELS 3 Zrotation Xrotation Yrotation\nEnd Site\n{\nOFFSET 0 1 0\n}\n}\n}\nMOTION\nFrames: 2\nFrame Time: 0.05\n"
         "0 0 0 0 0 0 0 0 0\n10 0 0 90 0 0 0 0 0\n";
  const auto j = nlohmann::json::parse(inspect(path, true, "0:2"));
  EXPECT_EQ(j["format"], "bvh");
  EXPECT_EQ(j["points"], 2);
  EXPECT_EQ(j["labels"], nlohmann::json({"Hips", "Arm"}));
  EXPECT_EQ(j["frames"], 2);
  EXPECT_NEAR(j["frame_time"].get<double>(), 0.05, 1e-12);
  EXPECT_NEAR(j["rate"].get<double>(), 20.0, 1e-9);
  EXPECT_TRUE(j["analog_rate"].is_null());
  ASSERT_EQ(j["joints"].size(), 2u);
  EXPECT_EQ(j["joints"][1]["parent"], "Hips");
  EXPECT_EQ(j["joints"][0]["channels"][3], "Zrotation");
  // Frame 0: root at its OFFSET, arm 5 above. Frame 1: root at OFFSET + (10,0,0), turned 90
  // degrees about Z: the arm's (0,5,0) becomes (-5,0,0).
  const auto w0 = j["data"][0]["world"], w1 = j["data"][1]["world"];
  EXPECT_EQ(w0[0], nlohmann::json({1.0, 2.0, 3.0}));
  EXPECT_EQ(w0[1], nlohmann::json({1.0, 7.0, 3.0}));
  EXPECT_NEAR(w1[1][0].get<double>(), 6.0, 1e-9);
  EXPECT_NEAR(w1[1][1].get<double>(), 2.0, 1e-9);
  const std::string text = inspect(path, false, "1:2");
  EXPECT_NE(text.find("joints: 2"), std::string::npos) << text;
  EXPECT_NE(text.find("Arm (parent Hips"), std::string::npos) << text;
  EXPECT_NE(text.find("frame 1:"), std::string::npos) << text;
}

}  // namespace
}  // namespace boneless
