// `boneless bench` and `boneless generate subdivide` run as a user runs them: the report JSON
// (file and --json) is the documented format with every frame counted, the PNG decodes to the
// plot, and bad input is one line on stderr, exit 2, with no output written or replaced.
// The real case is tests/cli/bench_cli_real_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "assets/humanoid.h"
#include "assets/shapes.h"
#include "meshio/marker_map.h"
#include "meshio/mesh_io.h"
#include "mocap_io/c3d_writer.h"
#include "runtime/image.h"
#include "support/run_command.h"

namespace boneless {
namespace {

using test::quote;
using test::run_command;

const std::string kExe = BONELESS_EXE;

struct Scene {
  std::filesystem::path dir, mesh, markers, rig, clip;
};

// A 5K humanoid (mesh file, marker map, rig) and 16 frames of its walk, built through the CLI.
const Scene& scene() {
  static const Scene s = [] {
    Scene s;
    s.dir = std::filesystem::temp_directory_path() / ("boneless_bench_cli_" + std::to_string(::getpid()));
    std::filesystem::create_directories(s.dir);
    s.mesh = s.dir / "h.obj";
    s.markers = s.dir / "h.markers.json";
    s.rig = s.dir / "h.rig";
    s.clip = s.dir / "walk.c3d";
    auto g = run_command(kExe + " generate humanoid --vertices 5000 -o " + quote(s.mesh) + " --markers " + quote(s.markers));
    EXPECT_EQ(g.exit_code, 0) << g.err;
    auto b = run_command(kExe + " bake " + quote(s.mesh) + " --markers " + quote(s.markers) + " -o " + quote(s.rig));
    EXPECT_EQ(b.exit_code, 0) << b.err;
    mocap::C3dWriteSpec spec;
    spec.rate = 60;
    for (const auto& m : humanoid_landmark_points()) spec.labels.push_back(m.name);
    mocap::write_c3d(s.clip, spec, 16, [](std::int64_t k, mocap::C3dFrame& f) {
      auto m = humanoid_walk_markers(double(k) / 60.0);
      f.xyz.resize(m.size());
      f.valid.assign(m.size(), 1);
      for (std::size_t i = 0; i < m.size(); ++i) f.xyz[i] = m[i] * 1000.0f;
    });
    return s;
  }();
  return s;
}

std::string bench(const std::string& args) {
  return kExe + " bench " + quote(scene().rig) + " " + quote(scene().clip) + " " + args;
}

TEST(BenchCli, WritesTheReportAndThePlot) {
  const Scene& s = scene();
  const auto json = s.dir / "r.json", png = s.dir / "r.png";
  auto r = run_command(bench("--threads 1,2 --frames 2:14 --baseline laplacian --warmup 2 --json -o " + quote(json) +
                             " --png " + quote(png)));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(test::read_text(json));
  EXPECT_EQ(nlohmann::json::parse(r.out), j);  // --json prints what -o wrote
  EXPECT_EQ(j["format"], "boneless-bench");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["frames"]["count"], 12);
  ASSERT_EQ(j["configs"].size(), 3u);
  for (const auto& c : j["configs"]) {
    EXPECT_EQ(c["per_frame"]["total_ms"].size(), 12u);
    EXPECT_EQ(c["per_frame"]["clip_frame"][0], 2);
    EXPECT_GE(c["decode_ms"]["p95"].get<double>(), c["decode_ms"]["median"].get<double>());
  }
  EXPECT_EQ(j["configs"][2]["method"], "laplacian");
  EXPECT_EQ(j["scaling"].size(), 2u);
  EXPECT_FALSE(j["machine"]["cpu_model"].get<std::string>().empty());
  const runtime::RgbaImage im = runtime::read_image(png);
  EXPECT_EQ(im.width, 1400u);
  EXPECT_GT(im.height, 3u * 260u);
}

TEST(BenchCli, TextSummaryByDefault) {
  auto r = run_command(bench("--threads 1 --frames 0:6 --warmup 0"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("median"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("load"), std::string::npos) << r.out;
}

// --render: every frame drawn offscreen and timed, the Vulkan device named (skipped without one).
TEST(BenchCli, RenderTimesEveryFrameOffscreen) {
  // lavapipe's bytes "leaked" after vkDestroyInstance under ASan (ENVIRONMENT.md).
  auto r = run_command("ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0 " +
                       bench("--threads 1 --frames 0:4 --warmup 0 --render --size 64x48 --json"));
  if (r.exit_code == 1 && r.err.find("Vulkan") != std::string::npos) GTEST_SKIP() << r.err;
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["render"]["width"], 64);
  EXPECT_EQ(j["render"]["height"], 48);
  EXPECT_FALSE(j["machine"]["vulkan_device"].get<std::string>().empty());
  ASSERT_EQ(j["configs"][0]["per_frame"]["render_ms"].size(), 4u);
  for (const auto& ms : j["configs"][0]["per_frame"]["render_ms"]) EXPECT_GT(ms.get<double>(), 0.0);
}

// Every bad input: exit 2, one line, and an existing output left as it was.
TEST(BenchCli, BadInputFailsCleanly) {
  const Scene& s = scene();
  const auto keep = s.dir / "keep.json", keep_png = s.dir / "keep.png";
  std::ofstream(keep) << "previous";
  std::ofstream(keep_png) << "previous";
  const std::string outs = " -o " + quote(keep) + " --png " + quote(keep_png);
  const std::vector<std::string> bad = {
      bench("--threads 0" + outs),
      bench("--threads 1,1" + outs),
      bench("--threads x" + outs),
      bench("--repeat 0" + outs),
      bench("--frames 9:3" + outs),
      bench("--frames 100:200" + outs),
      bench("--baseline cgal" + outs),
      bench("--render --size 7x7" + outs),
      bench("-o " + quote(s.dir / "no_such_dir" / "r.json")),
      bench("--png " + quote(s.dir / "r.jpg")),
      kExe + " bench " + quote(s.dir / "missing.rig") + " " + quote(s.clip) + outs,
      kExe + " bench " + quote(s.rig) + " " + quote(s.mesh) + outs,
  };
  for (const std::string& cmd : bad) {
    auto r = run_command(cmd);
    EXPECT_EQ(r.exit_code, 2) << cmd << "\n" << r.err;
    EXPECT_FALSE(r.err.empty()) << cmd;
    // One line of error (a progress bar may precede it only once decoding started, which it must not).
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << cmd << "\n" << r.err;
    EXPECT_EQ(test::read_text(keep), "previous") << cmd;
    EXPECT_EQ(test::read_text(keep_png), "previous") << cmd;
  }
  EXPECT_FALSE(std::filesystem::exists(s.dir / "no_such_dir"));
}

// `generate subdivide`: four times the triangles, the input's vertices first and unmoved, face
// groups carried, and the input's marker map bakes on the output.
TEST(BenchCli, GenerateSubdivideKeepsVertexIdsAndGroups) {
  const Scene& s = scene();
  Mesh grouped = read_mesh(s.mesh);
  grouped.face_labels.assign(grouped.triangle_count(), 0);
  for (std::size_t f = grouped.triangle_count() / 2; f < grouped.triangle_count(); ++f) grouped.face_labels[f] = 1;
  grouped.label_names = {"body", "helper"};
  const auto in = s.dir / "grouped.obj", out = s.dir / "sub.obj", rig = s.dir / "sub.rig";
  write_mesh(grouped, in);
  const Mesh before = read_mesh(in);
  auto r = run_command(kExe + " generate subdivide " + quote(in) + " -o " + quote(out) + " --times 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Mesh after = read_mesh(out);
  ASSERT_EQ(after.triangle_count(), 4 * before.triangle_count());
  ASSERT_GT(after.vertex_count(), before.vertex_count());
  for (std::size_t v = 0; v < before.vertex_count(); ++v) ASSERT_EQ(after.positions[v], before.positions[v]) << v;
  ASSERT_EQ(after.face_labels.size(), after.triangle_count());
  for (std::size_t f = 0; f < after.triangle_count(); ++f)
    ASSERT_EQ(after.label_names[after.face_labels[f]], before.label_names[before.face_labels[f / 4]]) << f;
  auto b = run_command(kExe + " bake " + quote(out) + " --markers " + quote(s.markers) + " --all-groups -o " + quote(rig));
  EXPECT_EQ(b.exit_code, 0) << b.err;
  for (const std::string& bad : {" generate subdivide -o " + quote(out),
                                 " generate subdivide " + quote(in) + " -o " + quote(out) + " --times 0",
                                 " generate subdivide " + quote(s.dir / "missing.obj") + " -o " + quote(out)}) {
    auto e = run_command(kExe + bad);
    EXPECT_EQ(e.exit_code, 2) << bad << "\n" << e.err;
  }
}

}  // namespace
}  // namespace boneless
