// `boneless export RIG CLIP -o anim.usda | anim.mdd | anim.glb | anim.pc2 | frames_%05d.obj`: the
// decoded animation for DCC tools and engines, the extension picking the format (pipeline/export.h;
// PC2 and MDD get the rest mesh beside them as .obj). `--keys N` and `--step` shape the glTF
// morph-target animation. `boneless export GLB --skinned -o truth.pc2|.usda|.glb`: the glTF's own
// skinning animation sampled at --fps (the accuracy harness's ground truth).
#include <cstdio>
#include <memory>
#include <optional>

#include "cli/clip_options.h"
#include "cli/command.h"
#include "cli/progress.h"
#include "core/error.h"
#include "pipeline/export.h"

namespace boneless::cli {
namespace {

struct ExportOptions {
  pipeline::PlaybackRequest request;
  std::string output;
  bool skinned = false;
  int animation = 0;
  std::optional<double> fps;
  std::size_t keys = 0;
  bool step = false;
};

void report(const pipeline::ExportResult& r, const std::string& output) {
  for (const auto& w : r.warnings) std::fprintf(stderr, "boneless: warning: %s\n", w.c_str());
  for (const auto& f : r.side_files) std::fprintf(stderr, "wrote %s\n", f.string().c_str());
  std::fprintf(stderr, "wrote %zu frames (%zu vertices each, %g fps) to %s\n", r.frames, r.vertices, r.fps, output.c_str());
  if (r.fell_back) std::fprintf(stderr, "boneless: warning: %zu frame(s) kept the last good pose\n", r.fell_back);
}

Registration reg{{"export", "Export a decoded clip (or a glTF's own skinning) as USD, MDD, glTF, PC2 or OBJ frames",
                  [](CLI::App& sub) {
                    auto o = std::make_shared<ExportOptions>();
                    add_clip_options(sub, o->request);  // RIG CLIP, --frames, --scale, --up, --align-frame, --threads
                    sub.get_option("clip")->required(false);  // --skinned takes a glTF and no clip
                    sub.add_option("-o,--output", o->output, "anim.usda | anim.mdd | anim.glb | anim.pc2 | frames_%05d.obj")
                        ->required();
                    sub.add_option("--fps", o->fps, "resample the clip to this rate (--skinned: samples per second, default 30)");
                    sub.add_option("--keys", o->keys, "glTF: this many key frames as morph targets (default: every frame)");
                    sub.add_flag("--step", o->step, "glTF: STEP interpolation of the weights (default LINEAR)");
                    sub.add_flag("--skinned", o->skinned, "export the glTF input's own skinning animation");
                    sub.add_option("--animation", o->animation, "--skinned: which glTF animation (default 0)");
                    return std::function<int()>([o] {
                      ProgressBar bar("export");
                      pipeline::ExportResult result;
                      if (o->skinned) {
                        if (!o->request.clip.empty())
                          throw InputError(o->request.clip.string(), "", "--skinned exports the glTF's own animation: give no clip");
                        pipeline::SkinnedExportRequest r;
                        r.gltf = o->request.rig;
                        r.animation = o->animation;
                        r.fps = o->fps.value_or(30.0);
                        r.output = o->output;
                        r.keys = o->keys;
                        r.step = o->step;
                        r.progress = [&](double f) { bar.update(f); };
                        result = pipeline::export_skinned(r);
                      } else {
                        if (o->request.clip.empty())
                          throw InputError(o->request.rig.string(), "", "export needs a clip (or --skinned with a glTF)");
                        pipeline::ExportRequest r;
                        r.playback = o->request;
                        r.playback.fps = o->fps.value_or(0.0);
                        r.output = o->output;
                        r.keys = o->keys;
                        r.step = o->step;
                        r.progress = [&](double f) { bar.update(f); };
                        result = pipeline::export_clip(r);
                      }
                      bar.done();
                      report(result, o->output);
                      return kExitOk;
                    });
                  }}};

}  // namespace
}  // namespace boneless::cli
