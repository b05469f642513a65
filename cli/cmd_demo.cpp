// `boneless demo`: the bundled default. Generates the humanoid, writes a procedural walk as a
// real C3D file (the same path a user's clip takes), bakes the rig, then plays it in a window
// when a display exists, or renders demo.mp4 when none does. Needs nothing from shared data.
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
  std::size_t vertices = 30000;
  double seconds = 6.0;
  double rate = 60.0;
  bool force_video = false;
  std::string size = "1280x720";
};

Registration reg{{"demo", "The bundled default: a generated character walks (window, or demo.mp4 headless)", [](CLI::App& sub) {
                    auto o = std::make_shared<DemoOptions>();
                    sub.add_option("-o,--output-dir", o->dir, "folder for the demo's files");
                    sub.add_option("--vertices", o->vertices, "character size (5000..200000 vertices)");
                    sub.add_option("--seconds", o->seconds, "clip length");
                    sub.add_flag("--video", o->force_video, "render demo.mp4 even when a display exists");
                    sub.add_option("--size", o->size, "image size WxH");
                    return std::function<int()>([o] {
                      ProgressBar bake_bar("bake  ");
                      const pipeline::DemoFiles files =
                          pipeline::prepare_demo(o->dir, o->vertices, o->seconds, o->rate, [&](double f) { bake_bar.update(f); });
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
                      const bool display = std::getenv("DISPLAY") != nullptr;
                      if (display && !o->force_video) {
                        r.target = runtime::RenderTarget::kWindow;
                        r.max_fps = 30.0;  // like `play --fps auto`: the 60 Hz walk shown at 30 fps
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
