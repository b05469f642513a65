// The player loop on the offscreen target with a synthetic source: every frame in order when
// rendering to file, stats and JSON, keys, source errors, real-time pacing and dropping.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "assets/shapes.h"
#include "runtime/player.h"
#include "runtime/synthetic_source.h"
#include "vulkan_env.h"

namespace boneless::runtime {
namespace {

RendererOptions quiet_options() {
  RendererOptions o;
  o.validation = true;
  return o;
}

// A window shows timings and the keys; a video or PNG file gets the frame number and clip time
// alone (keys and live timings mean nothing there), or no text at all.
TEST(Player, OverlayTextFitsWhereTheFramesGo) {
  BONELESS_OFFSCREEN_OR_SKIP(r, 160, 120, quiet_options());
  WavingSource source(make_capsule(0.2f, 1.0f, 16, 8, 4), 24, 30.0, 50);
  r->set_mesh(source.rest().vertex_count(), source.rest().triangles, {}, {});
  FrameStats last;
  last.frame = 3;
  PlayerOptions po;
  EXPECT_NE(Player(*r, source, po).overlay_text(last).find("space pause"), std::string::npos);
  po.overlay = PlayerOptions::Overlay::kCaption;
  EXPECT_EQ(Player(*r, source, po).overlay_text(last), "frame 3/24  0.10 s");
  po.overlay = PlayerOptions::Overlay::kNone;
  EXPECT_EQ(Player(*r, source, po).overlay_text(last), "");
}

TEST(Player, RenderToFileShowsEveryFrameInOrder) {
  BONELESS_OFFSCREEN_OR_SKIP(r, 160, 120, quiet_options());
  WavingSource source(make_capsule(0.2f, 1.0f, 16, 8, 4), 24, 30.0, 50);
  r->set_mesh(source.rest().vertex_count(), source.rest().triangles, {}, {});
  PlayerOptions po;
  po.real_time = false;
  std::vector<std::size_t> shown;
  std::vector<RgbaImage> images;
  std::size_t last_done = 0, last_total = 0;
  po.on_frame = [&](std::size_t f, const RgbaImage& im) {
    shown.push_back(f);
    if (f == 0 || f == 12) images.push_back(im);
  };
  po.on_progress = [&](std::size_t d, std::size_t t) { last_done = d, last_total = t; };
  Player player(*r, source, po);
  const PlaybackSummary s = player.run();
  ASSERT_EQ(shown.size(), 24u);
  for (std::size_t i = 0; i < shown.size(); ++i) EXPECT_EQ(shown[i], i);
  EXPECT_EQ(s.frames, 24u);
  EXPECT_EQ(s.dropped, 0u);
  EXPECT_EQ(s.late, 0u) << "not real time: no display deadline";
  EXPECT_EQ(last_done, 24u);
  EXPECT_EQ(last_total, 24u);
  ASSERT_EQ(images.size(), 2u);
  EXPECT_NE(images[0].pixels, images[1].pixels) << "the mesh moves between frames";
  for (const FrameStats& f : player.stats()) {
    EXPECT_GE(f.source_ms, 0);
    EXPECT_GT(f.render_ms, 0);
    EXPECT_GE(f.total_ms, f.render_ms);
    ASSERT_EQ(f.source_timings.size(), 1u);
    EXPECT_EQ(f.source_timings[0].first, "deform");
  }

  const auto path = std::filesystem::temp_directory_path() / ("boneless_stats_" + std::to_string(::getpid()) + ".json");
  write_stats_json(path, player.stats(), s);
  std::ifstream in(path);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["summary"]["frames"], 24);
  ASSERT_EQ(j["frames"].size(), 24u);
  EXPECT_EQ(j["frames"][3]["frame"], 3);
  EXPECT_TRUE(j["frames"][3]["source"].contains("deform"));
  EXPECT_NE(format_summary(s).find("24 frames"), std::string::npos);
  std::filesystem::remove(path);
  EXPECT_EQ(r->validation_errors() + r->validation_warnings(), 0u);
}

TEST(Player, RangeAndMaxFrames) {
  BONELESS_OFFSCREEN_OR_SKIP(r, 64, 48, quiet_options());
  WavingSource source(make_capsule(0.2f, 1.0f, 8, 4, 2), 50, 30.0);
  r->set_mesh(source.rest().vertex_count(), source.rest().triangles, {}, {});
  PlayerOptions po;
  po.real_time = false;
  po.first_frame = 10;
  po.end_frame = 20;
  Player a(*r, source, po);
  a.run();
  ASSERT_EQ(a.stats().size(), 10u);
  EXPECT_EQ(a.stats().front().frame, 10u);
  EXPECT_EQ(a.stats().back().frame, 19u);
  po.loop = true;
  po.max_frames = 25;
  Player b(*r, source, po);
  b.run();
  ASSERT_EQ(b.stats().size(), 25u);
  EXPECT_EQ(b.stats()[10].frame, 10u) << "looped back to the first frame";
}

class FailingSource final : public FrameSource {
 public:
  std::size_t frame_count() const override { return 10; }
  double frame_rate() const override { return 30; }
  void produce(std::size_t index, SourceFrame& out) override {
    if (index == 4) throw std::runtime_error("decoder failed at frame 4");
    out.positions = rest;
  }
  std::vector<Vec3f> rest;
};

TEST(Player, SourceErrorsReachTheCaller) {
  BONELESS_OFFSCREEN_OR_SKIP(r, 64, 48, quiet_options());
  const Mesh m = make_icosphere(1);
  r->set_mesh(m.vertex_count(), m.triangles, {}, {});
  FailingSource source;
  source.rest = m.positions;
  PlayerOptions po;
  po.real_time = false;
  Player player(*r, source, po);
  EXPECT_THROW(player.run(), std::runtime_error);
  EXPECT_EQ(player.stats().size(), 4u);
}

TEST(Player, KeysChangeState) {
  BONELESS_OFFSCREEN_OR_SKIP(r, 64, 48, quiet_options());
  WavingSource source(make_icosphere(1), 10, 30.0);
  Player player(*r, source, {});
  player.handle_key(Key::kPlus);
  EXPECT_DOUBLE_EQ(player.speed(), 2.0);
  player.handle_key(Key::kMinus);
  player.handle_key(Key::kMinus);
  EXPECT_DOUBLE_EQ(player.speed(), 0.5);
  const bool markers = r->options().markers;
  player.handle_key(Key::kM);
  EXPECT_NE(r->options().markers, markers);
  if (r->wireframe_supported()) {
    player.handle_key(Key::kW);
    EXPECT_TRUE(r->options().wireframe);
  }
  player.handle_key(Key::kSpace);
  EXPECT_TRUE(player.paused());
  player.handle_key(Key::kSpace);
  EXPECT_FALSE(player.paused());
  player.handle_key(Key::kRight);
  EXPECT_TRUE(player.paused()) << "stepping pauses";
}

// A source slower than the clip's rate: real-time playback drops frames to keep up; it never
// shows frames earlier than their time.
class SlowSource final : public FrameSource {
 public:
  std::size_t frame_count() const override { return 30; }
  double frame_rate() const override { return 100; }
  void produce(std::size_t, SourceFrame& out) override {
    std::this_thread::sleep_for(std::chrono::milliseconds(35));
    out.positions = rest;
  }
  std::vector<Vec3f> rest;
};

TEST(Player, RealTimeDropsFramesWhenTheSourceIsSlow) {
  BONELESS_OFFSCREEN_OR_SKIP(r, 64, 48, quiet_options());
  const Mesh m = make_icosphere(1);
  r->set_mesh(m.vertex_count(), m.triangles, {}, {});
  SlowSource source;
  source.rest = m.positions;
  Player player(*r, source, {});
  const PlaybackSummary s = player.run();
  EXPECT_LT(s.frames, 30u);
  EXPECT_GT(s.dropped, 0u);
  std::size_t accounted = 0, skipped = 0, late = 0;
  for (std::size_t i = 0; i < player.stats().size(); ++i) {
    accounted += 1 + player.stats()[i].dropped;
    skipped += player.stats()[i].dropped;
    late += player.stats()[i].late ? 1 : 0;
    if (i) {
      EXPECT_GT(player.stats()[i].frame, player.stats()[i - 1].frame);
    }
  }
  EXPECT_EQ(player.stats().back().frame + 1, accounted) << "shown + dropped = frames passed";
  // A 35 ms source at 100 Hz: frames arrive after their slot, so shown frames are late too, and
  // the summary counts both kinds.
  EXPECT_GT(late, 0u);
  EXPECT_EQ(s.late, late);
  EXPECT_EQ(s.dropped, skipped + late);
}

TEST(Player, RealTimeIsNeverFasterThanTheClip) {
  BONELESS_OFFSCREEN_OR_SKIP(r, 64, 48, quiet_options());
  // 30 fps, so a 64x48 frame is drawn well inside its period and would be shown early if the
  // player did not hold it back.
  WavingSource source(make_icosphere(1), 12, 30.0);
  r->set_mesh(source.rest().vertex_count(), source.rest().triangles, {}, {});
  PlayerOptions options;
  options.warmup_frames = 4;  // the schedule starts after these (shader compilation)
  Player player(*r, source, options);
  player.run();
  const auto& stats = player.stats();
  ASSERT_GT(stats.size(), options.warmup_frames + 1);
  // The schedule starts when the last warm-up frame w begins; frame k is due (k - k_w) / rate
  // after that and never shown before. (Summing the frames' own durations instead, as this test
  // once did, misses the bookkeeping between the schedule's start and w's draw: under load that
  // failed it by a fraction of a millisecond.)
  const std::size_t w = options.warmup_frames - 1;
  for (std::size_t i = w + 1; i < stats.size(); ++i) {
    EXPECT_NEAR(stats[i].due_ms, 1000.0 * double(stats[i].frame - stats[w].frame) / source.frame_rate(), 1e-3) << "frame " << i;
    EXPECT_GE(stats[i].shown_ms, stats[i].due_ms) << "frame " << i << " shown early";
  }
}

}  // namespace
}  // namespace boneless::runtime
