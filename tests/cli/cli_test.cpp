// The `boneless` executable as a user meets it: exit codes, one-line errors, outputs kept.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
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

TEST(Cli, MapZUpMeshWritesPreviewAndRefusesParallelFront) {
  BONELESS_REQUIRE_DATA("gltf/CesiumMan.glb");
  BONELESS_REQUIRE_DATA("c3d/cmu/85_02.c3d");
  auto dir = temp_dir();
  const std::string mesh = quote(test::data_file("gltf/CesiumMan.glb")), clip = quote(test::data_file("c3d/cmu/85_02.c3d"));
  // CesiumMan's mesh is z-up: the default facing (+z) is its up axis, which once failed an
  // internal assertion in the preview.
  auto r = run_command(kExe + " map " + mesh + " " + clip + " --mesh-up +z -o " + quote(dir / "cm.json") + " --png " +
                       quote(dir / "cm.png"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GT(std::filesystem::file_size(dir / "cm.png"), 1000u);
  EXPECT_NE(r.out.find("--mesh-front"), std::string::npos) << r.out;
  auto facing = run_command(kExe + " map " + mesh + " " + clip + " --mesh-up +z --mesh-front +x -o " + quote(dir / "cm2.json"));
  EXPECT_EQ(facing.exit_code, 0) << facing.err;
  auto parallel = run_command(kExe + " map " + mesh + " " + clip + " --mesh-up +z --mesh-front -z -o " + quote(dir / "cm3.json"));
  EXPECT_EQ(parallel.exit_code, 2);
  EXPECT_NE(parallel.err.find("--mesh-front"), std::string::npos) << parallel.err;
  EXPECT_EQ(std::count(parallel.err.begin(), parallel.err.end(), '\n'), 1) << parallel.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "cm3.json"));
}

TEST(Cli, BakeCarriesAnExternalTextureFileIntoTheRig) {
  BONELESS_REQUIRE_DATA("gltf/Fox_separate/Fox.gltf");
  auto dir = temp_dir();
  const std::string mesh = quote(test::data_file("gltf/Fox_separate/Fox.gltf"));
  auto s = run_command(kExe + " markers suggest " + mesh + " --count 20 -o " + quote(dir / "fox.json"));
  ASSERT_EQ(s.exit_code, 0) << s.err;
  auto b = run_command(kExe + " bake " + mesh + " --markers " + quote(dir / "fox.json") + " -o " + quote(dir / "fox.rig"));
  ASSERT_EQ(b.exit_code, 0) << b.err;
  // The PNG's bytes are inside the rig, so the rig plays textured wherever it is moved.
  const std::string rig = test::read_text(dir / "fox.rig");
  const std::string png = test::read_text(test::data_file("gltf/Fox_separate/Texture.png"));
  ASSERT_GT(png.size(), 1000u);
  EXPECT_NE(rig.find(png), std::string::npos);
}

// MakeHuman-style files hold helper geometry beside the body; baked with it, the helpers have no
// marker and fly off with the nearest ones. A mesh with a 'body' group bakes that group alone.
TEST(Cli, BakeTakesTheBodyGroupAndRemapsTheMarkers) {
  auto dir = temp_dir();
  {
    std::ofstream obj(dir / "groups.obj");
    // A helper triangle first, so the body's part ids differ from its file ids.
    obj << "v 5 5 5\nv 6 5 5\nv 5 6 5\n"
           "v 1 0 0\nv -1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nv 0 0 -1\n"
           "g helper\nf 1 2 3\n"
           "g body\nf 4 6 8\nf 6 5 8\nf 5 7 8\nf 7 4 8\nf 6 4 9\nf 5 6 9\nf 7 5 9\nf 4 7 9\n";
    std::ofstream(dir / "body.json") << R"({"markers": [{"name": "a", "vertex": 3}, {"name": "b", "vertex": 4}, {"name": "c", "vertex": 7}]})";
    std::ofstream(dir / "helper.json") << R"({"markers": [{"name": "a", "vertex": 3}, {"name": "h", "vertex": 0}]})";
    std::ofstream(dir / "targets.json") << R"({"targets": {"a": [1.5, 0, 0]}})";
  }
  const std::string obj = quote(dir / "groups.obj");
  auto b = run_command(kExe + " bake " + obj + " --markers " + quote(dir / "body.json") + " -o " + quote(dir / "g.rig"));
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_NE(b.out.find("baking face group 'body': 6 of 9 vertices"), std::string::npos) << b.out;
  // Marker "a" is file vertex 3, the body's vertex 0: moved along +x, the output's first vertex follows.
  auto d = run_command(kExe + " deform " + quote(dir / "g.rig") + " --targets " + quote(dir / "targets.json") + " -o " +
                       quote(dir / "out.obj"));
  ASSERT_EQ(d.exit_code, 0) << d.err;
  const std::string out = test::read_text(dir / "out.obj");
  std::istringstream lines(out);
  std::string line;
  std::vector<std::string> vertices;
  while (std::getline(lines, line))
    if (line.rfind("v ", 0) == 0) vertices.push_back(line);
  ASSERT_EQ(vertices.size(), 6u);
  EXPECT_EQ(vertices[0].rfind("v 1.5 0 0", 0), 0u) << vertices[0];

  // A marker on the helper is a one-line error naming it; --all-groups bakes everything.
  auto h = run_command(kExe + " bake " + obj + " --markers " + quote(dir / "helper.json") + " -o " + quote(dir / "h.rig"));
  EXPECT_EQ(h.exit_code, 2);
  EXPECT_NE(h.err.find("marker 'h': vertex 0 is not on face group 'body'"), std::string::npos) << h.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "h.rig"));
  auto all = run_command(kExe + " bake " + obj + " --markers " + quote(dir / "helper.json") + " -o " + quote(dir / "h.rig") +
                         " --all-groups");
  ASSERT_EQ(all.exit_code, 0) << all.err;
  EXPECT_NE(all.out.find("9 vertices"), std::string::npos) << all.out;
  auto missing = run_command(kExe + " bake " + obj + " --markers " + quote(dir / "body.json") + " -o " + quote(dir / "x.rig") +
                             " --group skirt");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("no face group named 'skirt'"), std::string::npos) << missing.err;
}

TEST(Cli, UnknownSubcommandOrOptionExitsTwo) {
  EXPECT_EQ(run_command(kExe + " frobnicate").exit_code, 2);
  EXPECT_EQ(run_command(kExe + " inspect --bogus x").exit_code, 2);
  EXPECT_EQ(run_command(kExe + " --help").exit_code, 0);
}

}  // namespace
}  // namespace boneless
