// `boneless edit` and `boneless morph` through the executable: every method runs and meets the
// handles; bad handles (out of range, duplicate, not finite, malformed) are a one-line error
// with exit 2 that leaves an existing output untouched; morph checks its inputs the same way.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "assets/shapes.h"
#include "meshio/mesh_io.h"
#include "support/run_command.h"

namespace boneless {
namespace {

namespace fs = std::filesystem;
using test::quote;
using test::run_command;

const std::string kExe = BONELESS_EXE;

class PyramidCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("boneless_pyramid_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    Mesh sphere = make_icosphere(2, 1.0f);
    for (Vec3f& p : sphere.positions) p.z() *= 2.0f;  // an ellipsoid: something to bend
    mesh_ = (dir_ / "in.obj").string();
    write_mesh(sphere, mesh_);
    count_ = sphere.vertex_count();
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write_text(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }

  fs::path dir_;
  std::string mesh_;
  std::size_t count_ = 0;
};

TEST_F(PyramidCli, EveryMethodMeetsTheHandles) {
  const std::string handles = write_text(
      "h.json", R"({"handles": [{"vertex": 0, "position": [0.3, 0.2, 2.2]}, {"vertex": 3, "position": [0, 0, -2]}]})");
  const Mesh in = read_mesh(mesh_);
  for (const std::string method : {"pyramid", "mean-value", "laplacian", "arap"}) {
    const std::string out = (dir_ / ("out_" + method + ".obj")).string();
    const std::string report = (dir_ / ("r_" + method + ".json")).string();
    const auto r = run_command(kExe + " edit " + quote(mesh_) + " --handles " + quote(handles) + " --method " + method +
                               " -o " + quote(out) + " --report " + quote(report));
    ASSERT_EQ(r.exit_code, 0) << method << ": " << r.err;
    const Mesh m = read_mesh(out);
    ASSERT_EQ(m.vertex_count(), count_) << method;
    EXPECT_LT((m.positions[3] - Vec3f(0, 0, -2)).norm(), 1e-4) << method;
    EXPECT_LT((m.positions[0] - Vec3f(0.3f, 0.2f, 2.2f)).norm(), 1e-4) << method;
    const std::string text = test::read_text(report);
    for (const char* key : {"\"seconds\"", "\"iterations\"", "\"energy\"", "\"largest_edge_stretch\""})
      EXPECT_NE(text.find(key), std::string::npos) << method << " report lacks " << key;
  }
}

TEST_F(PyramidCli, BadHandlesAreOneLineErrorsAndLeaveTheOutput) {
  const std::string out = (dir_ / "keep.obj").string();
  std::ofstream(out) << "previous content\n";
  const std::string n = std::to_string(count_);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"handles": [{"vertex": )" + n + R"(, "position": [0, 0, 0]}]})", "out of range"},
      {R"({"handles": [{"vertex": -1, "position": [0, 0, 0]}]})", "non-negative"},
      {R"({"handles": [{"vertex": 2, "position": [0, 0, 0]}, {"vertex": 2, "position": [1, 0, 0]}]})", "duplicate"},
      {R"({"handles": [{"vertex": 2, "position": [1e39, 0, 0]}]})", "not finite"},
      {R"({"handles": [{"vertex": 2, "position": [NaN, 0, 0]}]})", "malformed JSON"},
      {R"({"handles": [{"vertex": 2, "position": [0, 0]}]})", "[x, y, z]"},
      {R"({"handles": []})", "no handles"},
  };
  for (const auto& [json, reason] : cases) {
    const std::string handles = write_text("bad.json", json);
    const auto r = run_command(kExe + " edit " + quote(mesh_) + " --handles " + quote(handles) + " -o " + quote(out));
    EXPECT_EQ(r.exit_code, 2) << json;
    EXPECT_NE(r.err.find(reason), std::string::npos) << json << " -> " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(test::read_text(out), "previous content\n");
  }
}

TEST_F(PyramidCli, MorphWritesEveryFrameAndChecksItsInputs) {
  Mesh b = read_mesh(mesh_);
  for (Vec3f& p : b.positions) p = Vec3f(p.x() + 0.3f * p.z(), p.y(), p.z());
  const std::string target = (dir_ / "b.obj").string();
  write_mesh(b, target);
  for (const std::string method : {"pyramid", "linear"}) {
    const std::string pattern = (dir_ / (method + "_%03d.obj")).string();
    const std::string pc2 = (dir_ / (method + ".pc2")).string();
    const auto r = run_command(kExe + " morph " + quote(mesh_) + " " + quote(target) + " --frames 4 --method " + method +
                               " -o " + quote(pattern) + " --pc2 " + quote(pc2));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (int k = 0; k < 4; ++k) {
      char name[64];
      std::snprintf(name, sizeof name, "%s_%03d.obj", method.c_str(), k);
      ASSERT_TRUE(fs::exists(dir_ / name)) << name;
      EXPECT_EQ(read_mesh(dir_ / name).vertex_count(), count_);
    }
    EXPECT_EQ(fs::file_size(pc2), 32 + 4 * 12 * count_);  // PC2: 32-byte header, 4 frames
  }
  // A mesh with other vertices, a pattern without %d, one frame.
  write_mesh(make_icosphere(1, 1.0f), (dir_ / "small.obj").string());
  const std::string pattern = quote((dir_ / "m_%d.obj").string());
  for (const std::string& args :
       {quote(mesh_) + " " + quote((dir_ / "small.obj").string()) + " -o " + pattern,
        quote(mesh_) + " " + quote(target) + " -o " + quote((dir_ / "m.obj").string()),
        quote(mesh_) + " " + quote(target) + " --frames 1 -o " + pattern}) {
    const auto r = run_command(kExe + " morph " + args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

}  // namespace
}  // namespace boneless
