// `boneless crossparam A B --features F.json -o OUTDIR [--png P.png] [--report R.json]`:
// cross-parameterization and compatible remeshing of two genus-0 meshes with matching feature
// vertices (offline/crossparam, dissertation chapter 3). `--features A.vts,B.vts` reads two
// landmark files (one vertex id per line) instead of the JSON pairs.
#include <cstdio>
#include <memory>

#include "cli/command.h"
#include "cli/progress.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "meshio/mesh_io.h"
#include "offline/crossparam/crossparam.h"

namespace boneless::cli {
namespace {

struct CrossparamOptions {
  std::string a, b, features, output, png, morph_png, report;
  std::uint32_t vts_base = 0;
  int sweeps = 0, stretch_rounds = 8;
  double tolerance = 0.004;
};

std::vector<crossparam::FeaturePair> read_features(const CrossparamOptions& o) {
  const auto comma = o.features.find(',');
  if (comma == std::string::npos) return crossparam::read_features_json(o.features);
  return crossparam::read_features_vts(o.features.substr(0, comma), o.features.substr(comma + 1), o.vts_base);
}

Registration reg{{"crossparam", "cross-parameterize two genus-0 meshes and remesh them compatibly (chapter 3)",
                  [](CLI::App& sub) {
                    auto o = std::make_shared<CrossparamOptions>();
                    sub.add_option("a", o->a, "mesh A (OBJ, PLY, OFF, glTF)")->required();
                    sub.add_option("b", o->b, "mesh B")->required();
                    sub.add_option("--features,-f", o->features,
                                   "F.json ({\"pairs\": [[a, b], ...]}) or A.vts,B.vts (one vertex id per line)")
                        ->required();
                    sub.add_option("-o,--output", o->output, "folder for a_to_b.json, b_to_a.json, a_compatible.obj, "
                                                             "b_compatible.obj")
                        ->required();
                    sub.add_option("--png", o->png, "picture of the patches on A and B, features numbered");
                    sub.add_option("--morph-png", o->morph_png,
                                   "picture of a 5-frame linear morph A -> B carrying a texture painted on A");
                    sub.add_option("--report", o->report, "JSON report (seconds per stage, flips, distortion)");
                    sub.add_option("--vts-base", o->vts_base, "first vertex id in .vts files (0; TOSCA's are 1)");
                    sub.add_option("--smoothing-sweeps", o->sweeps, "smoothing sweeps across patches (default 0, off)");
                    sub.add_option("--stretch-rounds", o->stretch_rounds, "stretch reweighting rounds (default 8)");
                    sub.add_option("--tolerance", o->tolerance,
                                   "compatible-mesh tolerance, fraction of B's diagonal (default 0.004)");
                    return std::function<int()>([o] {
                      const Mesh a = read_mesh(o->a);
                      const Mesh b = read_mesh(o->b);
                      const auto pairs = read_features(*o);
                      if (!(o->tolerance > 0) || o->sweeps < 0 || o->stretch_rounds < 0)
                        throw InputError("", "", "--tolerance must be > 0, sweeps and rounds >= 0");
                      crossparam::Options opt;
                      opt.smoothing_sweeps = o->sweeps;
                      opt.stretch_rounds = o->stretch_rounds;
                      opt.remesh_tolerance = o->tolerance;
                      ProgressBar bar("crossparam");
                      opt.progress = [&bar](double f, const char*) { bar.update(f); };
                      const auto result = crossparam::cross_parameterize(a, b, pairs, opt, {o->a, o->b});
                      bar.done();
                      crossparam::write_outputs(result, o->output);
                      if (!o->png.empty()) crossparam::write_patch_png(a, b, result, pairs, o->png);
                      if (!o->morph_png.empty()) crossparam::write_morph_png(result, 5, o->morph_png);
                      if (!o->report.empty()) write_file_atomically(o->report, crossparam::report_json(result.report));
                      const auto& r = result.report;
                      std::printf("%zu features, %zu patches; flipped triangles A %zu, B %zu; compatible mesh %zu "
                                  "vertices, error %.3g%% of B's diagonal -> %s\n",
                                  r.features, r.patches, r.smoothed[0].flipped, r.smoothed[1].flipped,
                                  r.compatible_vertices, 100 * r.remesh_error[1], o->output.c_str());
                      return kExitOk;
                    });
                  }}};

}  // namespace
}  // namespace boneless::cli
