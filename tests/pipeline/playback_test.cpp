// The player's CLI end to end on a small generated character and clip: the decoded frames
// that `export` writes are the frames the decoder produces, `render` writes a video ffprobe
// reads with the expected size and frame count, `play --fps` paces a window to the display rate
// and locks its memory (sampled from /proc), and `demo` runs headless.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <sys/resource.h>
#include <unistd.h>

#include "pipeline/clip_source.h"
#include "assets/humanoid.h"
#include "meshio/marker_map.h"
#include "meshio/mesh_io.h"
#include "assets/shapes.h"
#include "mocap_io/c3d_writer.h"
#include "runtime/point_cache.h"
#include "solver/rig_file.h"
#include "support/run_command.h"
#include "support/test_data.h"

namespace boneless {
namespace {

using test::quote;
using test::run_command;

const std::string kExe = BONELESS_EXE;
// Commands that start Vulkan: under ASan, lavapipe's 112 bytes "leaked" after vkDestroyInstance
// (the driver is unloaded, so no suppression can match: ENVIRONMENT.md) would fail the run.
const std::string kVulkanExe = "ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0 " + kExe;

struct Scene {
  std::filesystem::path dir, mesh, rig, clip;
  Mesh humanoid;
};

// A 5K humanoid rig and 24 frames of its walk at 60 Hz (mm), built once.
const Scene& scene() {
  static const Scene s = [] {
    Scene s;
    s.dir = std::filesystem::temp_directory_path() / ("boneless_play_" + std::to_string(::getpid()));
    std::filesystem::create_directories(s.dir);
    s.rig = s.dir / "h.rig";
    s.clip = s.dir / "walk.c3d";
    s.mesh = s.dir / "h.ply";
    Mesh mesh = make_humanoid(5000);
    write_mesh(mesh, s.mesh);
    s.humanoid = mesh;
    std::vector<MarkerBinding> bindings;
    for (auto& [name, v] : humanoid_landmarks(mesh)) bindings.push_back({name, v});
    solver::save_rig(solver::bake_rig(mesh, bindings, {}), s.rig);
    mocap::C3dWriteSpec spec;
    spec.rate = 60;
    for (const auto& m : humanoid_landmark_points()) spec.labels.push_back(m.name);
    mocap::write_c3d(s.clip, spec, 24, [](std::int64_t k, mocap::C3dFrame& f) {
      auto m = humanoid_walk_markers(double(k) / 60.0);
      f.xyz.resize(m.size());
      f.valid.assign(m.size(), 1);
      for (std::size_t i = 0; i < m.size(); ++i) f.xyz[i] = m[i] * 1000.0f;
    });
    return s;
  }();
  return s;
}

TEST(Playback, ExportedPointCacheIsWhatTheDecoderProduces) {
  const Scene& s = scene();
  auto pc2 = s.dir / "anim.pc2";
  auto r = run_command(kExe + " export " + quote(s.rig) + " " + quote(s.clip) + " -o " + quote(pc2) + " --threads 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  runtime::PointCache cache = runtime::read_pc2(pc2);
  ASSERT_EQ(cache.frames.size(), 24u);
  EXPECT_TRUE(std::filesystem::exists(s.dir / "anim.obj"));

  pipeline::ClipSourceOptions options;
  options.decoder.threads = 1;
  pipeline::ClipSource source(std::make_shared<const solver::Rig>(solver::load_rig(s.rig)), s.clip, options);
  ASSERT_EQ(source.frame_count(), 24u);
  runtime::SourceFrame frame;
  for (std::size_t i = 0; i < source.frame_count(); ++i) {
    source.produce(i, frame);
    ASSERT_EQ(frame.positions.size(), cache.frames[i].size());
    for (std::size_t v = 0; v < frame.positions.size(); ++v)
      ASSERT_EQ(frame.positions[v], cache.frames[i][v]) << "frame " << i << " vertex " << v;
    EXPECT_FALSE(source.records()[i].fell_back);
  }
  // The character walks: frame 23 is 0.38 s of walking (about 0.46 m) ahead of frame 0.
  Vec3f c0 = Vec3f::Zero(), c23 = Vec3f::Zero();
  for (std::size_t v = 0; v < cache.frames[0].size(); ++v) c0 += cache.frames[0][v], c23 += cache.frames[23][v];
  EXPECT_GT((c23 - c0).norm() / float(cache.frames[0].size()), 0.3f);
}

// A video's caption names the clip frame when output frames are not clip frames (a range, or
// a resampled rate).
TEST(Playback, FrameLabelNamesTheClipFrame) {
  const Scene& s = scene();
  auto rig = std::make_shared<const solver::Rig>(solver::load_rig(s.rig));
  pipeline::ClipSourceOptions whole, range, halved;
  whole.decoder.threads = range.decoder.threads = halved.decoder.threads = 1;
  range.first_frame = 5;
  halved.output_fps = 30;  // the clip is 60 Hz
  EXPECT_EQ(pipeline::ClipSource(rig, s.clip, whole).frame_label(3), "");
  EXPECT_EQ(pipeline::ClipSource(rig, s.clip, range).frame_label(3), "clip frame 8");
  EXPECT_EQ(pipeline::ClipSource(rig, s.clip, halved).frame_label(3), "clip frame 6");
}

TEST(Playback, ZUpCharacterIsShownUprightAndExportedInItsOwnFrame) {
  const Scene& s = scene();
  // The same humanoid turned z-up (a quarter turn about x), baked with the same landmarks.
  const Eigen::Matrix3f to_z_up = Eigen::AngleAxisf(float(M_PI / 2), Vec3f::UnitX()).toRotationMatrix();
  Mesh zup = s.humanoid;
  for (Vec3f& p : zup.positions) p = to_z_up * p;
  std::vector<MarkerBinding> bindings;
  for (auto& [name, v] : humanoid_landmarks(s.humanoid)) bindings.push_back({name, v});
  auto rig = std::make_shared<const solver::Rig>(solver::bake_rig(zup, bindings, {}));
  auto extent = [](const std::vector<Vec3f>& p) {
    BoundingBox b = bounding_box(p);
    return Vec3f(b.max - b.min);
  };
  pipeline::ClipSourceOptions shown, exported;
  shown.decoder.threads = exported.decoder.threads = 1;
  exported.upright = false;
  pipeline::ClipSource a(rig, s.clip, shown), b(rig, s.clip, exported);
  EXPECT_TRUE(b.output_rotation().isIdentity());
  runtime::SourceFrame fa, fb;
  a.produce(5, fa);
  b.produce(5, fb);
  // Exported: the rig's own frame, tall along z. Shown: turned so the clip's up is +y.
  const Vec3f eb = extent(fb.positions), ea = extent(fa.positions);
  EXPECT_GT(eb.z(), 2.0f * eb.y());
  EXPECT_GT(ea.y(), 2.0f * ea.z());
  for (std::size_t v = 0; v < fa.positions.size(); v += 97)
    EXPECT_LT((fa.positions[v] - a.output_rotation() * fb.positions[v]).norm(), 1e-5f) << v;
  // The floor sits under the feet in the shown frame.
  float lowest = fa.positions[0].y();
  for (const Vec3f& p : fa.positions) lowest = std::min(lowest, p.y());
  EXPECT_NEAR(a.ground_height(), lowest, 0.05f * ea.y());
}

TEST(Playback, RenderWritesAVideoOfTheClip) {
  const Scene& s = scene();
  auto mp4 = s.dir / "walk.mp4";
  auto r = run_command(kVulkanExe + " render " + quote(s.rig) + " " + quote(s.clip) + " -o " + quote(mp4) +
                       " --size 320x240 --frames 4:16");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto probe = run_command("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                           "stream=width,height,nb_read_frames -of csv=p=0 " + quote(mp4));
  ASSERT_EQ(probe.exit_code, 0) << probe.err;
  EXPECT_EQ(probe.out, "320,240,12\n");
}

// `command` run in the background under a shell; while it runs, its VmLck (locked memory,
// kB, /proc/PID/status) is sampled every 20 ms. Returns the exit code and the largest sample.
struct Sampled {
  int exit_code = -1;
  long max_locked_kb = -1;
  std::string err;
};
Sampled run_sampling_locked_memory(const std::string& prefix, const std::string& command, const std::filesystem::path& dir,
                                   const std::string& tag) {
  const std::filesystem::path log = dir / (tag + ".vmlck");
  std::filesystem::remove(log);
  const std::string script = command + " & p=$!; while kill -0 $p 2>/dev/null; do grep VmLck /proc/$p/status >> " +
                             quote(log.string()) + " 2>/dev/null; sleep 0.02; done; wait $p";
  Sampled r;
  const auto c = run_command(prefix + " sh -c " + quote(script));
  r.exit_code = c.exit_code;
  r.err = c.err;
  std::istringstream in(test::read_text(log));
  std::string key;
  long kb = 0;
  std::string unit;
  while (in >> key >> kb >> unit) r.max_locked_kb = std::max(r.max_locked_kb, kb);
  return r;
}

// `play` in a window (Xvfb), as a user runs it: `--fps auto` shows the 60 Hz clip at 30 fps
// (every other frame), `--fps clip` at its own 60, `--fps 20` every third (--stats lists the
// display frames shown, by index). Real-time window playback locks its pages (mlockall; this test runs
// as root or without a memory-lock limit, where `play` locks), offscreen `render` does not.
TEST(Playback, PlayPacesToTheDisplayRateAndLocksItsMemory) {
  if (run_command("command -v xvfb-run").exit_code != 0) GTEST_SKIP() << "xvfb-run is not installed";
  const Scene& s = scene();
  rlimit limit{};
  ASSERT_EQ(getrlimit(RLIMIT_MEMLOCK, &limit), 0);
  const bool may_lock = limit.rlim_cur == RLIM_INFINITY || geteuid() == 0;
  const std::string xvfb = "xvfb-run -a -s '-screen 0 640x480x24 -nolisten tcp'";
  auto play = [&](const std::string& fps, const std::string& tag) {
    const std::filesystem::path stats = s.dir / (tag + ".json");
    const Sampled r = run_sampling_locked_memory(
        xvfb, kVulkanExe + " play " + quote(s.rig) + " " + quote(s.clip) + " --size 320x240 --threads 1 --fps " + fps +
                  " --stats " + quote(stats),
        s.dir, tag);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    std::vector<long> shown;
    if (std::filesystem::exists(stats)) {
      const nlohmann::json j = nlohmann::json::parse(test::read_text(stats));
      for (const auto& f : j["frames"]) shown.push_back(f["frame"].get<long>());
    }
    return std::make_pair(shown, r.max_locked_kb);
  };
  const auto [automatic, locked] = play("auto", "auto");
  const auto [clip, locked_clip] = play("clip", "clip");
  const auto [twenty, locked_twenty] = play("20", "twenty");
  // 24 clip frames span 23/60 s: 12 display frames at 30 fps, 24 at 60, 8 at 20. The player
  // shows the first 10 (warm-up) whatever the load, then skips late frames to catch up, so the
  // largest index shown tells the rate: below 12 at 30 fps, at or above it at 60, below 8 at 20.
  auto largest = [](const std::vector<long>& v) { return v.empty() ? -1L : *std::max_element(v.begin(), v.end()); };
  std::printf("play: largest display frame shown %ld / %ld / %ld (auto / clip / 20), VmLck %ld kB while playing\n",
              largest(automatic), largest(clip), largest(twenty), locked);
  EXPECT_GE(largest(automatic), 9);
  EXPECT_LT(largest(automatic), 12);
  EXPECT_GE(largest(clip), 12);
  EXPECT_LT(largest(clip), 24);
  EXPECT_EQ(largest(twenty), 7);
  for (const auto* shown : {&automatic, &clip, &twenty}) EXPECT_TRUE(std::is_sorted(shown->begin(), shown->end()));
  // Locked: the whole mapped process (binary, libraries, lavapipe), far over a few pages.
  ASSERT_GE(locked, 0) << "VmLck was never sampled";
  if (may_lock) {
    EXPECT_GT(locked, 20 * 1024);
    EXPECT_GT(locked_clip, 20 * 1024);
    EXPECT_GT(locked_twenty, 20 * 1024);
  }
  const Sampled render = run_sampling_locked_memory(
      "", kVulkanExe + " render " + quote(s.rig) + " " + quote(s.clip) + " -o " + quote(s.dir / "lock.mp4") +
              " --size 320x240 --threads 1",
      s.dir, "render");
  EXPECT_EQ(render.exit_code, 0) << render.err;
  ASSERT_GE(render.max_locked_kb, 0);
  EXPECT_EQ(render.max_locked_kb, 0);
}

TEST(Playback, BadInputsFailCleanlyAndKeepOutput) {
  const Scene& s = scene();
  auto out = s.dir / "keep.mp4";
  { std::ofstream(out) << "old"; }
  EXPECT_EQ(run_command(kExe + " render " + quote(s.rig) + " " + quote(s.clip) + " -o " + quote(out) + " --frames 9:3").exit_code, 2);
  EXPECT_EQ(run_command(kExe + " render " + quote(s.rig) + " " + quote(s.clip) + " -o " + quote(out) + " --size 33x20").exit_code, 2);
  auto bad_rig = s.dir / "bad.rig";
  { std::ofstream(bad_rig) << "not a rig"; }
  auto r = run_command(kExe + " render " + quote(bad_rig) + " " + quote(s.clip) + " -o " + quote(out));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.rig"), std::string::npos) << r.err;
  EXPECT_EQ(test::read_text(out), "old");
  EXPECT_EQ(run_command(kExe + " export " + quote(s.rig) + " " + quote(s.clip) + " -o " + quote(s.dir / "x.txt")).exit_code, 2);
  // An alignment frame past the clip's 24 names the option and the clip, on one line.
  auto past = run_command(kExe + " render " + quote(s.rig) + " " + quote(s.clip) + " -o " + quote(out) + " --align-frame 24");
  EXPECT_EQ(past.exit_code, 2);
  EXPECT_NE(past.err.find("--align-frame"), std::string::npos) << past.err;
  EXPECT_NE(past.err.find("24 frames"), std::string::npos) << past.err;
  EXPECT_EQ(std::count(past.err.begin(), past.err.end(), '\n'), 1) << past.err;
  EXPECT_EQ(test::read_text(out), "old");
}

// `--align-frame K` fits the retargeter's similarity on clip frame K, which maps that frame's
// marker centroid onto the rest marker vertices' centroid: in the exported frame K the marker
// vertices (held at their targets) are centred where they are at rest.
TEST(Playback, AlignFrameCentresThatFramesMarkersOnTheirVertices) {
  const Scene& s = scene();
  auto pc2 = s.dir / "aligned.pc2";
  auto r = run_command(kExe + " export " + quote(s.rig) + " " + quote(s.clip) + " -o " + quote(pc2) +
                       " --threads 1 --align-frame 20");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const runtime::PointCache cache = runtime::read_pc2(pc2);
  ASSERT_EQ(cache.frames.size(), 24u);
  const solver::Rig rig = solver::load_rig(s.rig);
  auto centroid_offset = [&](std::size_t frame) {
    Vec3f d = Vec3f::Zero();
    for (const MarkerBinding& m : rig.markers) d += cache.frames[frame][m.file_vertex] - s.humanoid.positions[m.file_vertex];
    return (d / float(rig.markers.size())).norm();
  };
  // The walk carries the body forward about 1.2 m/s: 20 frames at 60 Hz are about 0.4 m.
  EXPECT_LT(centroid_offset(20), 1e-4f);
  EXPECT_GT(centroid_offset(0), 0.2f);
}

// A marker map that records its fitted frame makes that frame the rig's default alignment: `bake`
// carries it into the rig, and `export` without --align-frame then writes the same bytes as the
// plain rig with --align-frame 20 (the flag stays an override).
TEST(Playback, TheMapsFittedFrameTravelsThroughTheRig) {
  const Scene& s = scene();
  MarkerMap map;
  for (auto& [name, v] : humanoid_landmarks(s.humanoid)) map.markers.push_back({name, v});
  map.align_frame = 20;
  write_marker_map(map, s.dir / "aligned20.json");
  const auto rig20 = s.dir / "aligned20.rig";
  auto b = run_command(kExe + " bake " + quote(s.mesh) + " --markers " + quote(s.dir / "aligned20.json") + " -o " + quote(rig20));
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(solver::load_rig(rig20).align_frame, std::optional<std::int64_t>(20));
  auto pc2 = [&](const std::filesystem::path& rig, const std::string& flags, const std::string& name) {
    auto r = run_command(kExe + " export " + quote(rig) + " " + quote(s.clip) + " -o " + quote(s.dir / name) +
                         " --threads 1" + flags);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return test::read_text(s.dir / name);
  };
  const std::string stored = pc2(rig20, "", "stored20.pc2");
  EXPECT_EQ(stored, pc2(s.rig, " --align-frame 20", "flag20.pc2"));
  EXPECT_NE(stored, pc2(s.rig, "", "default.pc2"));
  EXPECT_EQ(pc2(rig20, " --align-frame 0", "override0.pc2"), pc2(s.rig, " --align-frame 0", "flag0.pc2"));
}

// `map` finds the marker vertices from the clip alone: a capture of the subject standing in the
// mesh's pose, Z up, in millimetres, turned and moved in the capture volume.
TEST(Playback, MapRecoversTheLandmarksFromTheClip) {
  const Scene& s = scene();
  auto clip = s.dir / "standing.c3d";
  mocap::C3dWriteSpec spec;
  for (const auto& m : humanoid_landmark_points()) spec.labels.push_back(m.name);
  const Eigen::Matrix3f turn = (Eigen::AngleAxisf(0.7f, Vec3f::UnitZ()) * Eigen::AngleAxisf(1.5707963f, Vec3f::UnitX())).toRotationMatrix();
  mocap::write_c3d(clip, spec, 3, [&](std::int64_t, mocap::C3dFrame& f) {
    const auto& marks = humanoid_landmark_points();
    f.xyz.resize(marks.size());
    f.valid.assign(marks.size(), 1);
    for (std::size_t i = 0; i < marks.size(); ++i) f.xyz[i] = (turn * marks[i].rest + Vec3f(1.2f, -0.4f, 0.0f)) * 1000.0f;
  });
  auto map_path = s.dir / "found.markers.json";
  auto r = run_command(kExe + " map " + quote(s.mesh) + " " + quote(clip) + " -o " + quote(map_path));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.find("fitted on frame"), std::string::npos) << r.out;  // fitted on the player's default frame
  // Fitted on another frame, the map records it and `map` says so.
  auto other = run_command(kExe + " map " + quote(s.mesh) + " " + quote(clip) + " --frame 2 -o " + quote(s.dir / "f2.json"));
  ASSERT_EQ(other.exit_code, 0) << other.err;
  EXPECT_NE(other.out.find("fitted on frame 2"), std::string::npos) << other.out;
  EXPECT_EQ(read_marker_map(s.dir / "f2.json").align_frame, std::optional<std::int64_t>(2));
  MarkerMap found = read_marker_map(map_path, s.humanoid.vertex_count());
  EXPECT_EQ(found.align_frame, std::optional<std::int64_t>(0));
  EXPECT_FALSE(found.mesh_up);  // +y, the default, is not written
  auto truth = humanoid_landmarks(s.humanoid);
  ASSERT_EQ(found.markers.size(), truth.size());
  for (const auto& [name, vertex] : truth) {
    auto it = std::find_if(found.markers.begin(), found.markers.end(), [&](const auto& m) { return m.name == name; });
    ASSERT_NE(it, found.markers.end()) << name;
    // 1.8 m figure: within 4 cm of the vertex the marker was generated on (the markers float
    // up to 5 cm off the skin, so ICP against the surface settles a little off the truth).
    EXPECT_LT((s.humanoid.positions[it->file_vertex] - s.humanoid.positions[vertex]).norm(), 0.04f) << name;
  }
}

TEST(Playback, MarkersSuggestIsDeterministicAndSpread) {
  const Scene& s = scene();
  auto a = s.dir / "a.json", b = s.dir / "b.json";
  ASSERT_EQ(run_command(kExe + " markers suggest " + quote(s.mesh) + " --count 25 -o " + quote(a)).exit_code, 0);
  ASSERT_EQ(run_command(kExe + " markers suggest " + quote(s.mesh) + " --count 25 -o " + quote(b)).exit_code, 0);
  EXPECT_EQ(test::read_text(a), test::read_text(b));
  MarkerMap m = read_marker_map(a, s.humanoid.vertex_count());
  ASSERT_EQ(m.markers.size(), 25u);
  float closest = 1e9f;
  for (std::size_t i = 0; i < m.markers.size(); ++i)
    for (std::size_t j = i + 1; j < m.markers.size(); ++j)
      closest = std::min(closest, (s.humanoid.positions[m.markers[i].file_vertex] - s.humanoid.positions[m.markers[j].file_vertex]).norm());
  EXPECT_GT(closest, 0.03f);  // no two suggestions bunched together on a 1.8 m figure
}

TEST(Playback, AccuracyReportsBothMethods) {
  BONELESS_REQUIRE_DATA("gltf/RiggedSimple.glb");
  auto r = run_command(kExe + " accuracy " + quote(test::data_file("gltf/RiggedSimple.glb")) + " --markers 20 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* method : {"boneless", "laplacian"}) {
    ASSERT_TRUE(j.contains(method)) << method;
    EXPECT_GE(j[method]["max_error_pct"].get<double>(), j[method]["mean_error_pct"].get<double>());
    EXPECT_GE(j[method]["mean_error_pct"].get<double>(), 0.0);
  }
}

TEST(Playback, DemoRendersHeadless) {
  auto dir = scene().dir / "demo";
  auto r = run_command("env -u DISPLAY " + kVulkanExe + " demo --video --vertices 5000 --seconds 0.25 --size 160x120 -o " + quote(dir));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto probe = run_command("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                           "stream=width,height,nb_read_frames -of csv=p=0 " + quote(dir / "demo.mp4"));
  EXPECT_EQ(probe.out, "160,120,15\n");
  for (const char* f : {"humanoid.glb", "humanoid.markers.json", "walk.c3d", "humanoid.rig"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
}

}  // namespace
}  // namespace boneless
