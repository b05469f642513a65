// A reader's warnings reach the user in every command that plays or exports a clip (issue 17):
// `export`, `render` and `play` of a truncated C3D say that it is truncated, one line on stderr,
// and `render --stats` / `play --stats` put the same line in their JSON report; the frames written
// are the file's complete ones.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "assets/humanoid.h"
#include "assets/shapes.h"
#include "meshio/mesh_io.h"
#include "mocap_io/c3d_reader.h"
#include "mocap_io/c3d_writer.h"
#include "runtime/point_cache.h"
#include "solver/rig_file.h"
#include "support/run_command.h"

namespace boneless {
namespace {

namespace fs = std::filesystem;
using test::quote;
using test::run_command;

const std::string kExe = BONELESS_EXE;
// lavapipe "leaks" a few bytes after vkDestroyInstance under ASan (ENVIRONMENT.md).
const std::string kVulkanExe = "ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0 " + kExe;

constexpr int kStated = 20, kKept = 7;

struct Scene {
  fs::path dir, rig, full, cut;
};

// A 2K humanoid rig, its 20-frame walk as a C3D, and that file cut after 7.5 frames.
const Scene& scene() {
  static const Scene s = [] {
    Scene s;
    s.dir = fs::temp_directory_path() / ("boneless_warnings_" + std::to_string(::getpid()));
    fs::create_directories(s.dir);
    s.rig = s.dir / "h.rig";
    s.full = s.dir / "walk.c3d";
    s.cut = s.dir / "walk_cut.c3d";
    Mesh mesh = make_humanoid(2000);
    std::vector<MarkerBinding> bindings;
    for (auto& [name, v] : humanoid_landmarks(mesh)) bindings.push_back({name, v});
    solver::save_rig(solver::bake_rig(mesh, bindings, {}), s.rig);
    mocap::C3dWriteSpec spec;
    spec.rate = 60;
    for (const auto& m : humanoid_landmark_points()) spec.labels.push_back(m.name);
    mocap::write_c3d(s.full, spec, kStated, [](std::int64_t k, mocap::C3dFrame& f) {
      auto m = humanoid_walk_markers(double(k) / 60.0);
      f.xyz.resize(m.size());
      f.valid.assign(m.size(), 1);
      for (std::size_t i = 0; i < m.size(); ++i) f.xyz[i] = m[i] * 1000.0f;
    });
    const mocap::C3dInfo info = mocap::C3dReader(s.full).info();
    const std::string bytes = test::read_text(s.full);
    const std::size_t keep = std::size_t(info.data_start + kKept * info.frame_bytes + info.frame_bytes / 2);
    EXPECT_LT(keep, bytes.size());
    std::ofstream(s.cut, std::ios::binary) << bytes.substr(0, keep);
    return s;
  }();
  return s;
}

// The stderr lines that carry the truncation warning.
std::vector<std::string> truncation_lines(const std::string& err) {
  std::vector<std::string> out;
  std::istringstream in(err);
  for (std::string line; std::getline(in, line);)
    if (line.find("truncated") != std::string::npos) out.push_back(line);
  return out;
}

// The one line a command must print for the cut file: a warning naming the file and both counts.
void expect_one_truncation_line(const std::string& err) {
  const auto lines = truncation_lines(err);
  ASSERT_EQ(lines.size(), 1u) << err;
  EXPECT_EQ(lines[0].rfind("boneless: warning: walk_cut.c3d: ", 0), 0u) << lines[0];
  EXPECT_NE(lines[0].find(std::to_string(kKept) + " complete frames of the " + std::to_string(kStated)),
            std::string::npos) << lines[0];
}

// The JSON report's warnings hold the same text as the stderr line (without "boneless: warning: ").
void expect_report_warns(const fs::path& stats, const std::string& err) {
  const auto j = nlohmann::json::parse(test::read_text(stats));
  ASSERT_TRUE(j.contains("warnings")) << stats;
  const std::string line = truncation_lines(err).at(0);
  const std::string text = line.substr(std::string("boneless: warning: ").size());
  const auto& w = j["warnings"];
  EXPECT_NE(std::find(w.begin(), w.end(), text), w.end()) << j["warnings"].dump();
}

TEST(ReaderWarnings, ExportOfATruncatedC3dSaysSoAndWritesTheCompleteFrames) {
  const Scene& s = scene();
  const fs::path out = s.dir / "cut.pc2";
  auto r = run_command(kExe + " export " + quote(s.rig) + " " + quote(s.cut) + " -o " + quote(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_one_truncation_line(r.err);
  EXPECT_EQ(runtime::read_pc2(out).frames.size(), std::size_t(kKept));
  // The whole file: no such warning, every frame.
  const fs::path whole = s.dir / "whole.pc2";
  auto w = run_command(kExe + " export " + quote(s.rig) + " " + quote(s.full) + " -o " + quote(whole));
  ASSERT_EQ(w.exit_code, 0) << w.err;
  EXPECT_TRUE(truncation_lines(w.err).empty()) << w.err;
  EXPECT_EQ(runtime::read_pc2(whole).frames.size(), std::size_t(kStated));
}

TEST(ReaderWarnings, RenderOfATruncatedC3dSaysSoOnStderrAndInItsReport) {
  const Scene& s = scene();
  const fs::path frames = s.dir / "render", stats = s.dir / "render.json";
  fs::create_directories(frames);
  auto r = run_command(kVulkanExe + " render " + quote(s.rig) + " " + quote(s.cut) + " -o " +
                       quote(frames / "f_%05d.png") + " --size 64x48 --fps 60 --stats " + quote(stats));
  if (r.exit_code != 0 && r.err.find("Vulkan") != std::string::npos) GTEST_SKIP() << "no Vulkan device: " << r.err;
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_one_truncation_line(r.err);
  expect_report_warns(stats, r.err);
  const auto count = std::distance(fs::directory_iterator(frames), fs::directory_iterator());
  EXPECT_EQ(count, kKept);
}

TEST(ReaderWarnings, PlayOfATruncatedC3dSaysSoOnStderrAndInItsReport) {
  const Scene& s = scene();
  if (run_command("command -v xvfb-run").exit_code != 0) GTEST_SKIP() << "xvfb-run is not installed";
  const fs::path stats = s.dir / "play.json";
  auto r = run_command("xvfb-run -a -s '-screen 0 640x480x24 -nolisten tcp' env " + kVulkanExe + " play " +
                       quote(s.rig) + " " + quote(s.cut) + " --size 160x120 --fps clip --stats " + quote(stats));
  if (r.exit_code != 0 && r.err.find("Vulkan") != std::string::npos) GTEST_SKIP() << "no Vulkan device: " << r.err;
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_one_truncation_line(r.err);
  expect_report_warns(stats, r.err);
  const auto j = nlohmann::json::parse(test::read_text(stats));
  EXPECT_EQ(j["summary"]["frames"].get<int>(), kKept);
}

}  // namespace
}  // namespace boneless
