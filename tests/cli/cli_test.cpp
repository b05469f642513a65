// The `boneless` executable as a user meets it: exit codes, one-line errors, outputs kept.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "support/run_command.h"
#include "support/test_data.h"

namespace boneless {
namespace {

using test::quote;
using test::run_command;

const std::string kExe = BONELESS_EXE;

std::filesystem::path temp_dir() {
  auto d = std::filesystem::temp_directory_path() / ("boneless_cli_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

TEST(Cli, GenerateThenInspectHumanoid) {
  auto dir = temp_dir();
  auto mesh = dir / "h.ply";
  auto markers = dir / "h.markers.json";
  auto g = run_command(kExe + " generate humanoid --vertices 5000 -o " + quote(mesh) + " --markers " + quote(markers));
  ASSERT_EQ(g.exit_code, 0) << g.err;
  auto r = run_command(kExe + " inspect --json " + quote(mesh));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["closed"].get<bool>());
  EXPECT_TRUE(j["manifold"].get<bool>());
  EXPECT_EQ(j["components"].get<int>(), 1);
  EXPECT_EQ(j["genus"].get<int>(), 0);
  EXPECT_NEAR(j["vertices"].get<double>(), 5000.0, 750.0);
  nlohmann::json m = nlohmann::json::parse(test::read_text(markers));
  EXPECT_EQ(m["markers"].size(), 40u);
  auto human = run_command(kExe + " inspect " + quote(mesh));
  EXPECT_EQ(human.exit_code, 0);
  EXPECT_NE(human.out.find("genus 0"), std::string::npos) << human.out;
}

TEST(Cli, InspectGltfListsSkinsJointsAnimations) {
  BONELESS_REQUIRE_DATA("gltf/Fox.glb");
  auto r = run_command(kExe + " inspect --json " + quote(test::data_file("gltf/Fox.glb")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  // MANIFEST: 1728 vertices at 290 distinct positions, 24 joints, animations Survey/Walk/Run.
  EXPECT_EQ(j["vertices"].get<int>(), 1728);
  EXPECT_EQ(j["welded_vertices"].get<int>(), 290);
  ASSERT_EQ(j["skins"].size(), 1u);
  EXPECT_EQ(j["joint_count"].get<int>(), 24);
  ASSERT_EQ(j["animations"].size(), 3u);
  EXPECT_EQ(j["animations"][0]["name"], "Survey");
  EXPECT_EQ(j["animations"][2]["name"], "Run");
  EXPECT_GT(j["animations"][1]["duration"].get<double>(), 0.0);
  auto human = run_command(kExe + " inspect " + quote(test::data_file("gltf/Fox.glb")));
  EXPECT_NE(human.out.find("skins 1, joints 24, animations 3"), std::string::npos) << human.out;
}

TEST(Cli, BadFileIsOneLineAndExitTwo) {
  auto dir = temp_dir();
  auto bad = dir / "broken.off";
  {
    std::ofstream f(bad);
    f << "OFF\n4 2 0\n0 0 0\n1 0 0\n";  // truncated: 2 of 4 vertices
  }
  auto r = run_command(kExe + " inspect " + quote(bad));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("broken.off"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_TRUE(r.out.empty());

  auto missing = run_command(kExe + " inspect " + quote(dir / "nope.obj"));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("no such file"), std::string::npos);
}

TEST(Cli, FailedWriteKeepsExistingOutput) {
  auto dir = temp_dir();
  auto out = dir / "keep.obj";
  {
    std::ofstream f(out);
    f << "precious\n";
  }
  // An out-of-range vertex count is refused before anything is written.
  auto r = run_command(kExe + " generate humanoid --vertices 10 -o " + quote(out));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(test::read_text(out), "precious\n");
}

TEST(Cli, UnknownSubcommandOrOptionExitsTwo) {
  EXPECT_EQ(run_command(kExe + " frobnicate").exit_code, 2);
  EXPECT_EQ(run_command(kExe + " inspect --bogus x").exit_code, 2);
  EXPECT_EQ(run_command(kExe + " --help").exit_code, 0);
}

}  // namespace
}  // namespace boneless
