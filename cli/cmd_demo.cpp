// `boneless demo`: the bundled default. A real character driven by real markers: the MakeHuman
// body and CMU capture 85_02 from assets/demo (assets/NOTICE), baked here, then played in a window
// when a display exists, or rendered to demo.mp4 when none does; the camera follows the body.
// `--generated` (or `--vertices N`) plays a generated humanoid on a procedural walk written as a
// real C3D file instead. Needs nothing from shared data.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "cli/command.h"
#include "cli/clip_options.h"
#include "pipeline/demo.h"
#include "pipeline/playback.h"
#include "cli/progress.h"
#include "core/error.h"
#include "runtime/video_writer.h"

namespace boneless::cli {
namespace {

struct DemoOptions {
  std::string dir = "boneless-demo";
  bool generated = false;
  std::size_t vertices = 30000;
  double seconds = 0;  // 0: the whole bundled clip, 6 s of the generated walk
  double rate = 60.0;
  bool force_video = false;
  std::string size = "1280x720";
};

Registration reg{{"demo", "The bundled default: a real body driven by real markers (window, or demo.mp4 headless)", [](CLI::App& sub) {
                    auto o = std::make_shared<DemoOptions>();
                    sub.add_option("-o,--output-dir", o->dir, "folder for the demo's files");
                    sub.add_flag("--generated", o->generated, "a generated humanoid on a procedural walk instead");
                    auto* vertices = sub.add_option("--vertices", o->vertices, "generated humanoid's size (5000..200000 vertices; implies --generated)");
                    sub.add_option("--seconds", o->seconds, "play this many seconds of the clip (generated: the walk's length, default 6)");
                    sub.add_flag("--video", o->force_video, "render demo.mp4 even when a display exists");
                    sub.add_option("--size", o->size, "image size WxH");
                    return std::function<int()>([o, vertices] {
                      if (o->seconds < 0) throw InputError("--seconds", "", "must be positive");
                      const bool generated = o->generated || vertices->count() > 0;
                      ProgressBar bake_bar("bake  ");
                      auto progress = [&](double f) { bake_bar.update(f); };
                      const pipeline::DemoFiles files =
                          generated ? pipeline::prepare_demo(o->dir, o->vertices, o->seconds > 0 ? o->seconds : 6.0, o->rate, progress)
                                    : pipeline::prepare_bundled_demo(o->dir, pipeline::bundled_assets_dir(), progress);
                      bake_bar.done();
                      std::fprintf(stderr, "demo: %s (%zu vertices), %s (%zu markers), %s (%.0f frames at %.0f Hz)\n",
                                   files.mesh.string().c_str(), files.vertices, files.markers.string().c_str(),
                                   files.marker_count, files.clip.string().c_str(), files.frames, files.rate);
                      const std::filesystem::path dir(o->dir);
                      const auto rig_path = files.rig, clip_path = files.clip;

                      pipeline::PlaybackRequest r;
                      r.rig = rig_path;
                      r.clip = clip_path;
                      pipeline::parse_size(o->size, r.width, r.height);
                      r.follow = true;  // the body stays large and in view as it moves
                      if (!generated) {
                        r.max_fps = 30.0;  // the 120 Hz capture shown at 30 fps, every 4th frame
                        if (o->seconds > 0) r.frames = "0:" + std::to_string(std::max<long long>(1, std::llround(o->seconds * files.rate)));
                      }
                      const bool display = std::getenv("DISPLAY") != nullptr;
                      if (display && !o->force_video) {
                        r.target = runtime::RenderTarget::kWindow;
                        r.max_fps = 30.0;  // like `play --fps auto`: a faster clip shown at 30 fps
                        auto source = pipeline::make_clip_source(r);
                        pipeline::run_playback(r, *source);
                        return kExitOk;
                      }
                      const auto video_path = dir / "demo.mp4";
                      r.target = runtime::RenderTarget::kOffscreen;
                      r.real_time = false;
                      r.overlay = runtime::PlayerOptions::Overlay::kCaption;
                      auto source = pipeline::make_clip_source(r);
                      runtime::VideoWriter video(video_path, r.width, r.height, source->frame_rate());
                      ProgressBar bar("render");
                      r.on_frame = [&](std::size_t, const runtime::RgbaImage& pixels) { video.write_frame(pixels); };
                      r.on_progress = [&](std::size_t done, std::size_t total) { bar.update(double(done) / double(total)); };
                      pipeline::run_playback(r, *source);
                      video.close();
                      bar.done();
                      std::fprintf(stderr, "demo: no display, wrote %s (%llu frames)\n", video_path.string().c_str(),
                                   static_cast<unsigned long long>(video.frame_count()));
                      return kExitOk;
                    });
                  }}};

}  // namespace
}  // namespace boneless::cli
