// `boneless play RIG CLIP`: the character moves in a window, in real time.
#include <cstdlib>
#include <memory>

#include "cli/command.h"
#include "cli/playback.h"
#include "core/error.h"

namespace boneless::cli {
namespace {

struct PlayOptions {
  PlaybackRequest request;
  std::string size = "1280x720";
  bool no_vsync = false;
};

Registration reg{{"play", "Play a clip on a rig in a window (real time)", [](CLI::App& sub) {
                    auto o = std::make_shared<PlayOptions>();
                    add_clip_options(sub, o->request);
                    sub.add_option("--size", o->size, "window size WxH");
                    sub.add_option("--speed", o->request.speed, "playback speed factor");
                    sub.add_flag("--loop", o->request.loop, "restart at the end");
                    sub.add_flag("--no-vsync", o->no_vsync, "present without waiting for vertical sync");
                    sub.add_flag("--wireframe", o->request.wireframe, "start in wireframe");
                    sub.add_option("--stats", o->request.stats_json, "write per-frame statistics (JSON)");
                    sub.footer("Keys: space pause, right/. step, R restart, +/- speed, M markers, W wireframe, Esc quit.\n"
                               "Mouse: left drag orbit, right drag pan, wheel zoom.");
                    return std::function<int()>([o] {
                      if (!std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY"))
                        throw InputError("play", "", "no display (DISPLAY is not set); use `boneless render` to write a video");
                      parse_size(o->size, o->request.width, o->request.height);
                      o->request.vsync = !o->no_vsync;
                      o->request.target = runtime::RenderTarget::kWindow;
                      auto source = make_clip_source(o->request);
                      run_playback(o->request, *source);
                      return kExitOk;
                    });
                  }}};

}  // namespace
}  // namespace boneless::cli
