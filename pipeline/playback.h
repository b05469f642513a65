// What `play`, `render` and `demo` share: a rig and a clip turned into a player run on a
// renderer (window or offscreen), with the exit summary and optional per-frame statistics.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "pipeline/clip_source.h"
#include "runtime/player.h"
#include "runtime/renderer.h"

namespace boneless::pipeline {

struct PlaybackRequest {
  std::filesystem::path rig, clip;
  // "HOST[:PORT]": read the markers live from a Qualisys Track Manager real-time server (or
  // `boneless serve`) instead of `clip`; frames counts the frames to play ("A:B" or ":B").
  std::string live;
  runtime::RenderTarget target = runtime::RenderTarget::kWindow;
  std::uint32_t width = 1280, height = 720;
  std::string frames;           // "A:B" or ""
  bool real_time = true;
  bool loop = false;
  double speed = 1.0;
  bool vsync = true;
  runtime::WindowPresent present = runtime::WindowPresent::kAuto;
  bool wireframe = false;
  bool follow = false;          // the camera follows the character (runtime::PlayerOptions::follow)
  std::string stats_json;       // per-frame statistics file, or ""
  std::optional<double> bvh_scale;  // BVH units -> model units
  std::string up_axis;          // "", "y", "+z", ...
  std::optional<std::int64_t> align_frame;  // the clip frame the retargeter aligns on (default: its own)
  unsigned threads = 0;         // decoder threads (0: all cores)
  double fps = 0;               // > 0: resample the clip to this rate
  double max_fps = 0;           // fps 0: play clips faster than this at an integer fraction of
                                // their rate (see ClipSourceOptions::max_output_fps)
  bool upright = true;          // see ClipSourceOptions::upright (exports turn it off)
  bool print_warnings = true;   // make_clip_source prints the clip's warnings to stderr
  // Text over the frames: the window's timings and keys by default; `render` asks for the
  // caption (frame number and time) or nothing.
  runtime::PlayerOptions::Overlay overlay = runtime::PlayerOptions::Overlay::kFull;
  std::function<void(std::size_t, const runtime::RgbaImage&)> on_frame;
  std::function<void(std::size_t, std::size_t)> on_progress;
};

struct PlaybackResult {
  runtime::PlaybackSummary summary;
  std::size_t frames = 0;
  std::size_t fell_back = 0;
  double rate = 0;
};

// Parses "WxH" (both even, 16..8192); throws InputError naming `--size` otherwise.
void parse_size(const std::string& text, std::uint32_t& width, std::uint32_t& height);

// Loads the rig and opens the clip as a decoded frame source; prints its warnings to stderr
// (one line each, "boneless: warning: ...") unless request.print_warnings is false.
// Throws InputError for bad files or options.
std::unique_ptr<ClipSource> make_clip_source(const PlaybackRequest& request);

// Plays `source` on a renderer of the requested target; prints the summary to stderr.
// Throws std::runtime_error when no Vulkan device / display is available.
PlaybackResult run_playback(const PlaybackRequest& request, ClipSource& source);

}  // namespace boneless::pipeline
