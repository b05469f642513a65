// `boneless play RIG CLIP`: the character moves in a window, in real time.
#include <charconv>
#include <cstdlib>
#include <memory>

#include "cli/command.h"
#include "cli/clip_options.h"
#include "pipeline/playback.h"
#include "core/error.h"

namespace boneless::cli {
namespace {

struct PlayOptions {
  pipeline::PlaybackRequest request;
  std::string size = "1280x720";
  bool no_vsync = false;
  std::string fps = "auto";
  std::string present = "auto";
};

// The display rate `play` aims for when --fps is auto: what lavapipe holds at 1280x720 for a 50K
// to 100K-vertex character on 2 cores (BENCHMARKS.md). A faster clip is shown at an integer
// fraction of its rate (60 Hz -> 30 fps) instead of dropping every other frame.
constexpr double kAutoDisplayFps = 30.0;

void parse_fps(const std::string& text, pipeline::PlaybackRequest& r) {
  r.fps = 0;
  r.max_fps = 0;
  if (text == "auto") {
    r.max_fps = kAutoDisplayFps;
    return;
  }
  if (text == "clip") return;
  double v = 0;
  const auto res = std::from_chars(text.data(), text.data() + text.size(), v);
  if (res.ec != std::errc() || res.ptr != text.data() + text.size() || !(v > 0) || v > 1000)
    throw InputError("--fps", "", "expected auto, clip or a rate in (0, 1000] frames per second, got '" + text + "'");
  r.fps = v;
}

Registration reg{{"play", "Play a clip on a rig in a window (real time)", [](CLI::App& sub) {
                    auto o = std::make_shared<PlayOptions>();
                    add_clip_options(sub, o->request);
                    sub.add_option("--size", o->size, "window size WxH");
                    sub.add_option("--speed", o->request.speed, "playback speed factor");
                    sub.add_option("--fps", o->fps,
                                   "display rate: auto (default: the clip's rate, or an integer fraction of it "
                                   "at most 30 fps, e.g. 60 Hz -> 30), clip (the clip's own rate), or a number "
                                   "(the clip resampled in time, nearest frame)");
                    sub.add_flag("--loop", o->request.loop, "restart at the end");
                    sub.add_flag("--no-vsync", o->no_vsync, "present without waiting for vertical sync");
                    sub.add_option("--present", o->present,
                                   "auto (default: MIT-SHM on a software Vulkan device when the X server has no "
                                   "DRI3, e.g. lavapipe under Xvfb; else the swapchain), swapchain, shm")
                        ->check(CLI::IsMember({"auto", "swapchain", "shm"}));
                    sub.add_flag("--wireframe", o->request.wireframe, "start in wireframe");
                    sub.add_option("--stats", o->request.stats_json, "write per-frame statistics (JSON)");
                    sub.footer("Frames are paced to the display rate; one drawn after the next is due, or skipped to "
                               "catch up, counts as dropped (--stats: per-frame 'late' and 'dropped').\n"
                               "Keys: space pause, right/. step, R restart, +/- speed, M markers, W wireframe, Esc quit.\n"
                               "Mouse: left drag orbit, right drag pan, wheel zoom.");
                    return std::function<int()>([o] {
                      if (!std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY"))
                        throw InputError("play", "", "no display (DISPLAY is not set); use `boneless render` to write a video");
                      pipeline::parse_size(o->size, o->request.width, o->request.height);
                      parse_fps(o->fps, o->request);
                      o->request.vsync = !o->no_vsync;
                      o->request.present = o->present == "shm"         ? runtime::WindowPresent::kShm
                                           : o->present == "swapchain" ? runtime::WindowPresent::kSwapchain
                                                                       : runtime::WindowPresent::kAuto;
                      o->request.target = runtime::RenderTarget::kWindow;
                      auto source = pipeline::make_clip_source(o->request);
                      pipeline::run_playback(o->request, *source);
                      return kExitOk;
                    });
                  }}};

}  // namespace
}  // namespace boneless::cli
