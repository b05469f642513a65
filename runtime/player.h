// The player loop: a worker thread produces frame t+1 from the FrameSource (stream, decode ...)
// while the main thread renders frame t. Paced to the source's rate times a speed factor, or as
// fast as possible (render to file). Real time: frame f is due at start + f / rate; a frame drawn
// after the next one is due counts as dropped (shown late: the previous frame stayed up one period
// too long), and when the loop falls more than half a period behind it skips frames to catch up,
// each skipped frame counted as dropped. Keys:
// space pause, right/period step, R/home restart, +/- speed, M markers, W wireframe, Esc/Q quit.
#pragma once

#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

#include "runtime/camera.h"
#include "runtime/frame_source.h"
#include "runtime/frame_stats.h"
#include "runtime/renderer.h"

namespace boneless::runtime {

struct PlayerOptions {
  bool real_time = true;   // false: every frame, as fast as possible
  bool loop = false;       // restart at the end instead of returning
  double speed = 1.0;      // playback speed factor (real time)
  std::size_t first_frame = 0;
  std::size_t end_frame = std::numeric_limits<std::size_t>::max();  // exclusive; clamped to the clip
  std::size_t max_frames = 0;  // stop after this many frames shown (0: no limit)
  // Text over the frames: kFull, timings and the keys (a window); kCaption, the frame number and
  // clip time alone (a video or PNG file, where timings and keys mean nothing); kNone.
  enum class Overlay { kNone, kCaption, kFull };
  Overlay overlay = Overlay::kFull;
  std::size_t warmup_frames = 10;  // left out of the summary's timing statistics and
                                  // dropped_after_warmup; real time: the schedule starts after them
  std::optional<Camera> camera;   // default: framed on the source's bounds
  // Follow the character: the camera's target eases toward each frame's centre and its distance
  // makes the first frame's height fill `follow_fill` of the picture (a walk stays large and in view).
  bool follow = false;
  float follow_fill = 0.7f;
  // Called after each frame is drawn with its pixels (offscreen read-back): video / PNG output.
  std::function<void(std::size_t frame, const RgbaImage& pixels)> on_frame;
  // Called after each frame with (frames done, frames in the range).
  std::function<void(std::size_t done, std::size_t total)> on_progress;
};

class Player {
 public:
  // The renderer's mesh must already be set (vertex count = the source's positions).
  Player(Renderer& renderer, FrameSource& source, PlayerOptions options = {});

  // Plays until the range ends (without loop), the window closes, Esc/Q, or max_frames. Call
  // once per Player (statistics accumulate).
  // Rethrows exceptions from the source (worker thread), the renderer and the callbacks.
  PlaybackSummary run();
  const std::vector<FrameStats>& stats() const { return stats_; }

  // What a key does (the window's keys go through here; tests may call it directly).
  void handle_key(Key key);
  bool paused() const { return paused_; }
  double speed() const { return options_.speed; }

  // The overlay text (options().overlay) for a frame whose latest known timings are `last`.
  std::string overlay_text(const FrameStats& last) const;

 private:

  Renderer& renderer_;
  FrameSource& source_;
  PlayerOptions options_;
  std::vector<FrameStats> stats_;
  bool paused_ = false, step_ = false, restart_ = false, quit_ = false, rebase_ = false;
  double smoothed_[5] = {0, 0, 0, 0, 0};
  std::size_t dropped_total_ = 0, shown_ = 0, range_ = 0;
  float follow_height_ = 0;  // the subject's height on the first followed frame
};

}  // namespace boneless::runtime
