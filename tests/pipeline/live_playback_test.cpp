// Live input end to end: a clip replayed over the QTM real-time protocol on loopback and decoded
// through --live gives the frames the file's playback gives; a rig whose markers the server does
// not stream is a clear error; `render --live` of a 120 Hz replay reports drops and latency.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <thread>
#include <unistd.h>

#include "assets/humanoid.h"
#include "assets/shapes.h"
#include "core/error.h"
#include "meshio/mesh_io.h"
#include "mocap_io/c3d_writer.h"
#include "mocap_io/qtm_server.h"
#include "mocap_io/tcp_socket.h"
#include "pipeline/playback.h"
#include "solver/rig_file.h"
#include "support/run_command.h"

namespace boneless {
namespace {

using test::quote;
using test::run_command;
using namespace std::chrono_literals;

const std::string kExe = BONELESS_EXE;
const std::string kVulkanExe = "ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0 " + kExe;

struct LiveScene {
  std::filesystem::path dir, rig, clip, other_clip;
};

// A 5K humanoid rig; a clip of its own marker vertices (mm) that stands still for 1 s (30 frames),
// then turns and moves rigidly: whichever of the still frames a source aligns on, the targets
// are the same, so the live and file playbacks must agree frame for frame.
const LiveScene& scene() {
  static const LiveScene s = [] {
    LiveScene s;
    s.dir = std::filesystem::temp_directory_path() / ("boneless_live_" + std::to_string(::getpid()));
    std::filesystem::create_directories(s.dir);
    s.rig = s.dir / "h.rig";
    s.clip = s.dir / "rigid.c3d";
    s.other_clip = s.dir / "other.c3d";
    const Mesh mesh = make_humanoid(5000);
    std::vector<MarkerBinding> bindings;
    for (auto& [name, v] : humanoid_landmarks(mesh)) bindings.push_back({name, v});
    solver::save_rig(solver::bake_rig(mesh, bindings, {}), s.rig);
    mocap::C3dWriteSpec spec;
    spec.rate = 30;
    spec.units = "mm";
    for (const auto& b : bindings) spec.labels.push_back(b.name);
    mocap::write_c3d(s.clip, spec, 120, [&](std::int64_t k, mocap::C3dFrame& f) {
      const double t = double(std::max<std::int64_t>(0, k - 30)) / 30.0;
      const Eigen::Matrix3f r = Eigen::AngleAxisf(float(0.8 * t), Vec3f::UnitY()).toRotationMatrix();
      const Vec3f move(float(0.3 * t), 0.0f, float(0.1 * t));
      f.xyz.resize(bindings.size());
      f.valid.assign(bindings.size(), 1);
      for (std::size_t i = 0; i < bindings.size(); ++i)
        f.xyz[i] = (r * mesh.positions[bindings[i].file_vertex] + move) * 1000.0f;
    });
    spec.labels.assign({"A", "B", "C", "D"});
    mocap::write_c3d(s.other_clip, spec, 30, [](std::int64_t k, mocap::C3dFrame& f) {
      f.xyz = {Vec3f(0, 0, 0), Vec3f(100, 0, 0), Vec3f(0, 100, 0), Vec3f(0, 0, float(100 + k))};
      f.valid.assign(4, 1);
    });
    return s;
  }();
  return s;
}

TEST(LivePlayback, LiveFramesAreTheFilePlaybacksFrames) {
  mocap::QtmReplayServer server(mocap::open_marker_stream(scene().clip), "rigid.c3d", 0, {});
  server.start();
  pipeline::PlaybackRequest live;
  live.rig = scene().rig;
  live.live = "127.0.0.1:" + std::to_string(server.port());
  live.frames = ":40";
  live.print_warnings = false;
  auto live_source = pipeline::make_clip_source(live);
  ASSERT_NE(live_source->live(), nullptr);
  EXPECT_EQ(live_source->frame_count(), 40u);

  // The file's playback as make_clip_source builds it, less the motion transfer, which a live
  // stream does not get (its calibration samples frames across the whole clip).
  pipeline::ClipSourceOptions file_options;
  file_options.transfer_motion = false;
  file_options.decoder.threads = std::max(1u, std::thread::hardware_concurrency());
  auto file_source = std::make_unique<pipeline::ClipSource>(
      std::make_shared<const solver::Rig>(solver::load_rig(scene().rig)), scene().clip, file_options);

  runtime::SourceFrame a, b;
  std::uint32_t previous = 0;
  int compared = 0;
  for (std::size_t i = 0; i < 40; ++i) {
    live_source->produce(i, a);
    const std::uint32_t k = live_source->live()->last_frame_number();
    if (i > 0) {
      ASSERT_GT(k, previous);  // always a newer frame
    }
    previous = k;
    file_source->produce(k, b);  // same rate: output frame k is clip frame k
    ASSERT_EQ(a.positions.size(), b.positions.size());
    float worst = 0;
    for (std::size_t v = 0; v < a.positions.size(); ++v) worst = std::max(worst, (a.positions[v] - b.positions[v]).norm());
    const float diagonal = file_source->bounds().diagonal();
    EXPECT_LT(worst, 1e-4f * diagonal) << "output frame " << i << ", clip frame " << k;
    ++compared;
    if (k >= 115) break;  // the replay ends at frame 119
  }
  EXPECT_GE(compared, 10);
  for (const auto& r : live_source->records()) EXPECT_GE(r.packet_to_frame_ms, 0.0);
}

TEST(LivePlayback, MarkersTheServerDoesNotStreamAreAClearError) {
  mocap::QtmReplayServer server(mocap::open_marker_stream(scene().other_clip), "other.c3d", 0, {});
  server.start();
  pipeline::PlaybackRequest live;
  live.rig = scene().rig;
  live.live = "127.0.0.1:" + std::to_string(server.port());
  live.frames = ":10";
  try {
    pipeline::make_clip_source(live);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), live.live);
    EXPECT_NE(e.reason().find("markers are labels of this clip"), std::string::npos) << e.what();
  }
}

TEST(LivePlayback, ClipAndLiveTogetherOrNeitherAreRefused) {
  pipeline::PlaybackRequest r;
  r.rig = scene().rig;
  EXPECT_THROW(pipeline::make_clip_source(r), InputError);
  r.clip = scene().clip;
  r.live = "127.0.0.1:1";
  EXPECT_THROW(pipeline::make_clip_source(r), InputError);
}

// The bar: a 120 Hz replay over loopback decoded and rendered, with the median latency
// from packet to frame reported and every frame that could not be shown in time dropped.
TEST(LivePlayback, RenderLiveOfA120HzReplayReportsLatencyAndDrops) {
  int port;
  {
    mocap::TcpListener probe(0);
    port = probe.port();
  }
  const auto out = scene().dir / "live.mp4";
  const auto log = scene().dir / "serve.log";
  // serve in the background for at most 60 s; render takes 30 frames of it.
  const std::string serve = kExe + " serve " + quote(scene().clip) + " --rate 120 --loop --seconds 60 --port " +
                            std::to_string(port) + " > /dev/null 2> " + quote(log) + " & echo $!";
  auto started = run_command(serve);
  const long pid = std::atol(started.out.c_str());
  ASSERT_GT(pid, 0) << started.err;
  bool up = false;
  for (int i = 0; i < 100 && !up; ++i) {
    try {
      mocap::TcpSocket::connect("127.0.0.1", port, 200ms);
      up = true;
    } catch (const InputError&) {
      std::this_thread::sleep_for(100ms);
    }
  }
  ASSERT_TRUE(up) << "boneless serve did not start";
  auto r = run_command("env -u DISPLAY " + kVulkanExe + " render " + quote(scene().rig) + " --live 127.0.0.1:" +
                       std::to_string(port) + " --frames :30 --size 160x120 -o " + quote(out));
  run_command("kill " + std::to_string(pid));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("live: 127.0.0.1:" + std::to_string(port)), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("packet to decoded frame: median"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("dropped (newer ones arrived first)"), std::string::npos) << r.err;
  auto probe = run_command("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                           "stream=width,height,nb_read_frames -of csv=p=0 " + quote(out));
  EXPECT_EQ(probe.out, "160,120,30\n");
}

}  // namespace
}  // namespace boneless
