// `boneless bench RIG CLIP [--frames A:B] [--threads 1,2,4] [--repeat N] [--baseline arap|laplacian]
//   [--render --size WxH] [--json] [-o report.json] [--png plot.png]`: what a frame of this clip
// costs on this rig and machine (pipeline/bench.h), as text, JSON (README "The bench report") and a plot.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <thread>

#include "cli/command.h"
#include "cli/progress.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "offline/preview/preview.h"
#include "pipeline/bench.h"
#include "pipeline/bench_report.h"
#include "pipeline/playback.h"

namespace boneless::cli {
namespace {

struct BenchCliOptions {
  pipeline::BenchOptions bench;
  std::string threads;
  std::string size = "1280x720";
  std::optional<double> scale;
  std::optional<std::int64_t> align_frame;
  bool json = false;
  std::string output, png;
};

// An output's folder must exist and be writable before hours of decoding are spent.
void check_output(const std::string& path, const char* option, const char* extension) {
  if (path.empty()) return;
  const std::filesystem::path p(path);
  if (!extension[0] || p.extension() != extension)
    throw InputError(option, "", std::string("expected a ") + extension + " file, got '" + path + "'");
  const std::filesystem::path dir = p.parent_path().empty() ? std::filesystem::path(".") : p.parent_path();
  if (!std::filesystem::is_directory(dir) || ::access(dir.c_str(), W_OK) != 0)
    throw InputError(path, "", "its folder does not exist or is not writable");
  if (std::filesystem::is_directory(p)) throw InputError(path, "", "is a folder");
}

Registration reg{{"bench", "Frame-time benchmark of a rig on a clip: per-frame decode times, stages, threads, baseline",
                  [](CLI::App& sub) {
                    auto o = std::make_shared<BenchCliOptions>();
                    pipeline::BenchOptions& b = o->bench;
                    sub.add_option("rig", b.rig, "rig file from `boneless bake`")->required();
                    sub.add_option("clip", b.clip, "mocap clip (.c3d or .bvh)")->required();
                    sub.add_option("--frames", b.frames, "frames A:B of the clip (0-based, B exclusive)");
                    sub.add_option("--threads", o->threads, "decoder thread counts, e.g. 1,2,4 (default: 1 and all cores)");
                    sub.add_option("--repeat", b.repeat, "timed passes per configuration; per-frame times are their median (1)");
                    sub.add_option("--warmup", b.warmup, "frames decoded untimed before each configuration (10)");
                    sub.add_option("--baseline", b.baseline,
                                   "arap: eval's own ARAP (Sorkine & Alexa) with the same time per frame; laplacian: the "
                                   "linear Laplacian baseline");  // checked by run_bench: one line
                    sub.add_flag("--no-transfer", [o](std::int64_t) { o->bench.transfer_motion = false; },
                                 "C3D: pin the character to the subject's marker positions instead of carrying the motion "
                                 "to its proportions");
                    sub.add_flag("--render", b.render, "also time an offscreen Vulkan render of every frame");
                    sub.add_option("--size", o->size, "render size WxH (1280x720)");
                    sub.add_flag("--json", o->json, "print the report JSON instead of the text summary");
                    sub.add_option("-o,--output", o->output, "write the report JSON here (atomically)");
                    sub.add_option("--png", o->png, "plot: frame time per frame, stacked by stage, p95 lines");
                    sub.add_option("--scale", o->scale, "clip units to model units (default: from C3D POINT:UNITS; BVH 1)");
                    sub.add_option("--up", b.up_axis, "the clip's up axis (default: detected)");
                    sub.add_option("--align-frame", o->align_frame,
                                   "clip frame the markers are fitted on (default: the rig's, else the clip's own)");
                    return std::function<int()>([o] {
                      pipeline::BenchOptions& b = o->bench;
                      const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
                      if (o->threads.empty())
                        b.threads = cores > 1 ? std::vector<unsigned>{1, cores} : std::vector<unsigned>{1};
                      else
                        b.threads = pipeline::parse_thread_list(o->threads);
                      if (b.render) pipeline::parse_size(o->size, b.width, b.height);
                      b.bvh_scale = o->scale;
                      b.align_frame = o->align_frame;
                      check_output(o->output, "-o", ".json");
                      check_output(o->png, "--png", ".png");
                      ProgressBar bar("bench");
                      b.progress = [&bar](double f) { bar.update(f); };
                      const pipeline::BenchReport report = pipeline::run_bench(b);
                      bar.done();
                      const std::string json = pipeline::bench_report_json(report);
                      // Both outputs are made in memory first; each file is written atomically.
                      preview::RgbImage plot;
                      if (!o->png.empty()) plot = pipeline::plot_bench(report);
                      if (!o->output.empty()) write_file_atomically(o->output, json);
                      if (!o->png.empty()) preview::write_png(plot, o->png);
                      if (o->json)
                        std::cout << json;
                      else
                        std::cout << pipeline::bench_report_text(report);
                      for (const auto& w : report.warnings) std::fprintf(stderr, "boneless: warning: %s\n", w.c_str());
                      return kExitOk;
                    });
                  }}};

}  // namespace
}  // namespace boneless::cli
