// `boneless segment` through the executable: an L of two blocks gives a .seg with one label per
// face in file order and two parts, plus a picture; bad input (missing or corrupt mesh, bad
// --dmax) is a one-line error with exit 2 that leaves an existing output untouched.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "meshio/mesh_io.h"
#include "offline/shuffler/seg_file.h"
#include "support/run_command.h"
#include "test_shapes.h"

namespace boneless {
namespace {

namespace fs = std::filesystem;
using test::quote;
using test::run_command;

const std::string kExe = BONELESS_EXE;

class SegmentCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("boneless_segment_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    std::vector<std::array<int, 3>> cells;
    for (int x = 0; x < 4; ++x) cells.push_back({x, 0, 0});
    for (int y = 1; y < 4; ++y) cells.push_back({0, y, 0});
    Mesh l = test::make_polycube(cells, 4);
    l.face_labels.clear();
    mesh_ = (dir_ / "l.obj").string();
    write_mesh(l, mesh_);
    faces_ = l.triangles.size();
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
  std::string mesh_;
  std::size_t faces_ = 0;
};

TEST_F(SegmentCli, WritesOneLabelPerFaceAndAPicture) {
  const std::string out = (dir_ / "l.seg").string(), png = (dir_ / "l.png").string();
  const auto r = run_command(kExe + " segment " + quote(mesh_) + " -o " + quote(out) + " --png " + quote(png));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto labels = shuffler::read_seg(out, faces_);
  std::uint32_t parts = 0;
  for (auto l : labels) parts = std::max(parts, l + 1);
  EXPECT_EQ(parts, 2u);
  EXPECT_GT(fs::file_size(png), 1000u);
  EXPECT_NE(r.out.find("2 parts"), std::string::npos) << r.out;
}

TEST_F(SegmentCli, BadInputExitsTwoAndKeepsTheOutput) {
  const std::string out = (dir_ / "keep.seg").string();
  std::ofstream(out) << "previous content\n";
  const std::string corrupt = (dir_ / "bad.off").string();
  std::ofstream(corrupt) << "OFF\n3 1 0\n0 0 0\n1 0 0\n";
  for (const std::string args : {quote((dir_ / "missing.off").string()), quote(corrupt), quote(mesh_) + " --dmax 0",
                                 quote(mesh_) + " --dmax -1"}) {
    const auto r = run_command(kExe + " segment " + args + " -o " + quote(out));
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    EXPECT_EQ(test::read_text(out), "previous content\n") << args;
  }
}

}  // namespace
}  // namespace boneless
