// `boneless render RIG CLIP -o out.mp4 | out_%05d.png`: headless frames to video or images.
#include <cstdio>
#include <memory>

#include "cli/command.h"
#include "cli/clip_options.h"
#include "pipeline/playback.h"
#include "cli/progress.h"
#include "core/error.h"
#include "runtime/frame_output.h"

namespace boneless::cli {
namespace {

struct RenderOptions {
  pipeline::PlaybackRequest request;
  std::string output;
  std::string size = "1280x720";
  bool no_caption = false;
};

Registration reg{{"render", "Render a clip on a rig headless, to MP4 or a PNG sequence", [](CLI::App& sub) {
                    auto o = std::make_shared<RenderOptions>();
                    add_clip_options(sub, o->request);
                    sub.add_option("-o,--output", o->output, "out.mp4 (.mkv .mov) or out_%05d.png")->required();
                    sub.add_option("--size", o->size, "image size WxH (even)");
                    sub.add_option("--fps", o->request.fps, "output frame rate (default: the clip's)");
                    sub.add_flag("--wireframe", o->request.wireframe, "draw the wireframe");
                    sub.add_flag("--no-caption", o->no_caption, "no frame number and time over the frames");
                    sub.add_option("--stats", o->request.stats_json, "write per-frame statistics (JSON)");
                    return std::function<int()>([o] {
                      pipeline::PlaybackRequest& r = o->request;
                      pipeline::parse_size(o->size, r.width, r.height);
                      using Overlay = runtime::PlayerOptions::Overlay;
                      r.overlay = o->no_caption ? Overlay::kNone : Overlay::kCaption;
                      if (r.fps < 0) throw InputError("--fps", "", "must be positive");
                      r.target = runtime::RenderTarget::kOffscreen;
                      r.real_time = false;
                      auto source = pipeline::make_clip_source(r);
                      // Opened before the first frame so a bad name fails before any work.
                      auto output = runtime::open_frame_output(o->output, r.width, r.height, source->frame_rate());
                      ProgressBar bar("render");
                      std::size_t written = 0;
                      r.on_frame = [&](std::size_t, const runtime::RgbaImage& pixels) { output->write(written++, pixels); };
                      r.on_progress = [&](std::size_t done, std::size_t total) { bar.update(double(done) / double(total)); };
                      pipeline::run_playback(r, *source);
                      output->close();
                      bar.done();
                      std::fprintf(stderr, "wrote %zu frames to %s\n", written, o->output.c_str());
                      return kExitOk;
                    });
                  }}};

}  // namespace
}  // namespace boneless::cli
