// `boneless accuracy GLB [--markers K] [--json] [--drop F] [--fps N] [--animation A] [-o OUT]`:
// measured animation accuracy against a skinned glTF character's own animation (eval/accuracy.h):
// mean and max vertex error in % of height for boneless and the Laplacian baseline.
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli/command.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "meshio/gltf_io.h"
#include "eval/accuracy.h"

namespace boneless::cli {
namespace {

struct AccuracyCliOptions {
  std::string file;
  std::size_t markers = 40;
  bool json = false;
  bool per_frame = false;
  double drop = 0;
  std::uint64_t seed = 1;
  double fps = 30;
  int animation = 0;
  unsigned threads = 1;
  bool no_laplacian = false;
  double extremity = 1.0, curvature = 0.5;
  std::size_t worst = 0;
  int gn_iterations = -1, relax_sweeps = -1;
  std::string output;
};

Registration reg{{"accuracy", "vertex error of boneless vs a skinned glTF animation (and the Laplacian baseline)",
                  [](CLI::App& sub) {
                    auto o = std::make_shared<AccuracyCliOptions>();
                    sub.add_option("glb", o->file, "skinned, animated .glb / .gltf")->required();
                    sub.add_option("--markers,-k", o->markers, "markers chosen by the suggester (default 40)");
                    sub.add_flag("--json", o->json, "print JSON (mean_error_pct, max_error_pct per method)");
                    sub.add_flag("--per-frame", o->per_frame, "include per-frame errors in the JSON");
                    sub.add_option("--drop", o->drop, "fraction of markers lost for the whole run, in [0, 1)");
                    sub.add_option("--seed", o->seed, "seed of the dropped subset");
                    sub.add_option("--fps", o->fps, "frames sampled per second of animation (default 30)");
                    sub.add_option("--animation", o->animation, "glTF animation index (default 0)");
                    sub.add_option("--threads", o->threads, "decoder threads (default 1)");
                    sub.add_flag("--no-laplacian", o->no_laplacian, "skip the Laplacian baseline");
                    sub.add_option("--extremity-weight", o->extremity, "marker suggester bias toward extremities (1)");
                    sub.add_option("--curvature-weight", o->curvature, "marker suggester bias toward curvature (0.5)");
                    sub.add_option("--worst", o->worst,
                                   "also report the N vertices with the largest error (body part, nearest marker)");
                    sub.add_option("--gn-iterations", o->gn_iterations,
                                   "diagnosis: Gauss-Newton steps per frame (default: the decoder's)");
                    sub.add_option("--relax-sweeps", o->relax_sweeps,
                                   "diagnosis: full-resolution relaxation sweeps (default: the decoder's)");
                    sub.add_option("-o,--output", o->output, "also write the JSON here (atomically)");
                    return std::function<int()>([o] {
                      const GltfAsset asset = read_gltf(o->file);
                      eval::AccuracyOptions opt;
                      opt.markers = o->markers;
                      opt.drop_fraction = o->drop;
                      opt.seed = o->seed;
                      opt.fps = o->fps;
                      opt.animation = o->animation;
                      opt.threads = o->threads;
                      opt.laplacian = !o->no_laplacian;
                      opt.extremity_weight = o->extremity;
                      opt.curvature_weight = o->curvature;
                      opt.worst = o->worst;
                      opt.gn_iterations = o->gn_iterations;
                      opt.relax_sweeps = o->relax_sweeps;
                      if (!(o->extremity >= 0 && o->curvature >= 0))
                        throw InputError("", "", "suggester weights must be non-negative");
                      const eval::AccuracyReport r = eval::run_accuracy(asset, opt, o->file);
                      const std::string json = eval::accuracy_json(r, o->per_frame);
                      if (!o->output.empty()) write_file_atomically(o->output, json);
                      if (o->json)
                        std::cout << json;
                      else
                        std::cout << eval::accuracy_text(r);
                      return r.frames_fell_back == r.frames.size() ? kExitFailure : kExitOk;
                    });
                  }}};

}  // namespace
}  // namespace boneless::cli
