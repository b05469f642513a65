// `boneless crossparam` end to end: good input writes the four outputs, the report and the
// picture; each bad input exits 2 with one line and writes nothing.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "meshio/mesh_io.h"
#include "support/run_command.h"
#include "tests/offline/crossparam/test_meshes.h"

namespace boneless::crossparam {
namespace {

namespace fs = std::filesystem;
using test::quote;
using test::run_command;

class CrossparamCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("crossparam_cli_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    write_mesh(test::deformed_sphere_a(), dir_ / "a.obj");
    write_mesh(test::deformed_sphere_b(), dir_ / "b.obj");
    std::ofstream(dir_ / "f.json") << "{\"pairs\": [[0,0],[1,1],[2,2],[3,3],[4,4],[5,5],[6,6],[7,7]]}";
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string command(const std::string& features, const std::string& a = "a.obj") const {
    return std::string(BONELESS_EXE) + " crossparam " + quote((dir_ / a).string()) + " " +
           quote((dir_ / "b.obj").string()) + " --features " + features + " -o " + quote((dir_ / "out").string()) +
           " --report " + quote((dir_ / "r.json").string()) + " --png " + quote((dir_ / "p.png").string());
  }
  void expect_bad(const std::string& cmd, const std::string& says) {
    const auto r = run_command(cmd);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "out"));
    EXPECT_FALSE(fs::exists(dir_ / "r.json"));
    EXPECT_FALSE(fs::exists(dir_ / "p.png"));
  }
  fs::path dir_;
};

TEST_F(CrossparamCli, WritesMapsMeshesReportAndPicture) {
  const auto r = run_command(command(quote((dir_ / "f.json").string())));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"a_to_b.json", "b_to_a.json", "a_compatible.obj", "b_compatible.obj"})
    EXPECT_TRUE(fs::exists(dir_ / "out" / f)) << f;
  EXPECT_TRUE(fs::exists(dir_ / "p.png"));
  const std::string report = test::read_text(dir_ / "r.json");
  EXPECT_NE(report.find("\"patches\": 12"), std::string::npos) << report;
  const Mesh ca = read_mesh(dir_ / "out" / "a_compatible.obj"), cb = read_mesh(dir_ / "out" / "b_compatible.obj");
  EXPECT_EQ(ca.triangles, cb.triangles);
  const std::string map = test::read_text(dir_ / "out" / "a_to_b.json");
  EXPECT_EQ(std::count(map.begin(), map.end(), '['), std::ptrdiff_t(test::deformed_sphere_a().vertex_count()) + 1);
}

TEST_F(CrossparamCli, VtsFeatures) {
  std::ofstream(dir_ / "a.vts") << "0\n1\n2\n3\n4\n5\n";
  std::ofstream(dir_ / "b.vts") << "0 0 0 0\n1\n2\n3\n4\n5\n";
  const auto r = run_command(command(quote((dir_ / "a.vts").string() + "," + (dir_ / "b.vts").string())));
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST_F(CrossparamCli, BadInputExitsTwoAndWritesNothing) {
  Mesh open = test::deformed_sphere_a();
  open.triangles.pop_back();
  write_mesh(open, dir_ / "open.obj");
  expect_bad(command(quote((dir_ / "f.json").string()), "open.obj"), "not closed");
  std::ofstream(dir_ / "few.json") << "{\"pairs\": [[0,0],[1,1],[2,2]]}";
  expect_bad(command(quote((dir_ / "few.json").string())), "at least 4");
  std::ofstream(dir_ / "dup.json") << "{\"pairs\": [[0,0],[1,1],[2,2],[3,1]]}";
  expect_bad(command(quote((dir_ / "dup.json").string())), "duplicate");
  std::ofstream(dir_ / "range.json") << "{\"pairs\": [[0,0],[1,1],[2,2],[3,99999]]}";
  expect_bad(command(quote((dir_ / "range.json").string())), "out of range");
  expect_bad(command(quote((dir_ / "missing.json").string())), "cannot open");
}

}  // namespace
}  // namespace boneless::crossparam
