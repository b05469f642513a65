// `boneless contours` and `boneless fit-contours` as a user meets them: outputs, reports, and bad
// input (a camera that sees nothing, a contour of fewer than 3 points, points off the image)
// failing with one line and exit 2, leaving an existing output untouched.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "assets/shapes.h"
#include "meshio/mesh_io.h"
#include "support/run_command.h"

namespace boneless {
namespace {

using test::quote;
using test::read_text;
using test::run_command;

const std::string kExe = BONELESS_EXE;

std::filesystem::path temp_dir() {
  auto d = std::filesystem::temp_directory_path() / ("boneless_contours_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

const char* kCamera = R"({"width": 256, "height": 256, "fov_y_deg": 30, "eye": [0, 0, 4], "target": [0, 0, 0], "up": [0, 1, 0]})";

bool one_line(const std::string& err) {
  return !err.empty() && err.find('\n') == err.size() - 1;
}

TEST(ContoursCli, ContoursThenFitOfAnEllipsoid) {
  const auto dir = temp_dir();
  Mesh sphere = make_icosphere(4, 1.0f);
  write_mesh(sphere, dir / "sphere.obj");
  Mesh ellipsoid = sphere;
  for (Vec3f& p : ellipsoid.positions) p = Vec3f(1.2f * p.x(), 0.85f * p.y(), p.z());
  write_mesh(ellipsoid, dir / "ellipsoid.obj");
  write_text(dir / "cam.json", kCamera);

  auto c = run_command(kExe + " contours " + quote((dir / "ellipsoid.obj").string()) + " --camera " +
                       quote((dir / "cam.json").string()) + " -o " + quote((dir / "c.json").string()) + " --png " +
                       quote((dir / "c.png").string()));
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const auto doc = nlohmann::json::parse(read_text(dir / "c.json"));
  ASSERT_GE(doc["contours"].size(), 1u);
  EXPECT_EQ(doc["contours"][0]["points"].size(), doc["contours"][0]["vertices"].size());
  EXPECT_TRUE(std::filesystem::file_size(dir / "c.png") > 100);

  auto f = run_command(kExe + " fit-contours " + quote((dir / "sphere.obj").string()) + " --contours " +
                       quote((dir / "c.json").string()) + " -o " + quote((dir / "fit.obj").string()) + " --report " +
                       quote((dir / "r.json").string()) + " --png " + quote((dir / "fit.png").string()));
  ASSERT_EQ(f.exit_code, 0) << f.err;
  const auto report = nlohmann::json::parse(read_text(dir / "r.json"));
  EXPECT_GE(report["iterations"].get<int>(), 1);
  EXPECT_GT(report["seconds"].get<double>(), 0.0);
  EXPECT_GE(report["max_contour_distance_px"].get<double>(), report["mean_contour_distance_px"].get<double>());
  EXPECT_GT(report["views"][0]["matched"].get<int>(), 0);
  const Mesh fitted = read_mesh(dir / "fit.obj");
  ASSERT_EQ(fitted.vertex_count(), sphere.vertex_count());
  // The sphere widened toward the ellipsoid's 1.2 in x and flattened toward its 0.85 in y.
  const BoundingBox box = bounding_box(fitted.positions);
  EXPECT_GT(box.extent().x(), 2.0f * 1.05f);
  EXPECT_LT(box.extent().y(), 2.0f * 0.95f);
  EXPECT_TRUE(std::filesystem::file_size(dir / "fit.png") > 100);
}

TEST(ContoursCli, BadInputIsOneLineAndExitTwo) {
  const auto dir = temp_dir();
  write_mesh(make_icosphere(2, 1.0f), dir / "s.obj");
  write_text(dir / "away.json",
             R"({"width": 256, "height": 256, "fov_y_deg": 30, "eye": [0, 0, 4], "target": [0, 0, 9], "up": [0, 1, 0]})");
  write_text(dir / "keep.json", "keep");
  auto r = run_command(kExe + " contours " + quote((dir / "s.obj").string()) + " --camera " +
                       quote((dir / "away.json").string()) + " -o " + quote((dir / "keep.json").string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_NE(r.err.find("sees nothing"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(dir / "keep.json"), "keep");

  const std::string cam = kCamera;
  write_text(dir / "two.json", "{\"camera\": " + cam + R"(, "contours": [{"points": [[10, 10], [20, 20]]}]})");
  write_text(dir / "off.json", "{\"camera\": " + cam + R"(, "contours": [{"points": [[10, 10], [20, 20], [300, 20]]}]})");
  write_text(dir / "far.json", "{\"camera\": " + cam + R"(, "contours": [{"points": [[10, 10], [20, 20], [30, 10]]}]})");
  write_text(dir / "far_cam.json",
             "{\"camera\": " +
                 std::string(R"({"width": 256, "height": 256, "fov_y_deg": 30, "eye": [0, 0, 4], "target": [0, 0, 9], "up": [0, 1, 0]})") +
                 R"(, "contours": [{"points": [[10, 10], [20, 20], [30, 10]]}]})");
  write_text(dir / "keep.obj", "keep");
  for (const char* name : {"two.json", "off.json", "far_cam.json"}) {
    auto f = run_command(kExe + " fit-contours " + quote((dir / "s.obj").string()) + " --contours " +
                         quote((dir / name).string()) + " -o " + quote((dir / "keep.obj").string()));
    EXPECT_EQ(f.exit_code, 2) << name << ": " << f.err;
    EXPECT_TRUE(one_line(f.err)) << name << ": " << f.err;
    EXPECT_EQ(read_text(dir / "keep.obj"), "keep") << name;
  }
  write_text(dir / "feat.json", R"({"pairs": [[5000, [10, 10]]]})");
  auto f = run_command(kExe + " fit-contours " + quote((dir / "s.obj").string()) + " --contours " +
                       quote((dir / "far.json").string()) + " --features " + quote((dir / "feat.json").string()) +
                       " -o " + quote((dir / "keep.obj").string()));
  EXPECT_EQ(f.exit_code, 2) << f.err;
  EXPECT_TRUE(one_line(f.err)) << f.err;
}

}  // namespace
}  // namespace boneless
