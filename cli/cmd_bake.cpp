// `boneless bake MESH --markers MAP.json -o RIG [--opt-level 0.03]`: builds the mean-value
// hierarchy of a character (dissertation chapter 6) and writes the rig file.
#include <cstdio>

#include "cli/command.h"
#include "cli/progress.h"
#include "core/error.h"
#include "core/marker_map.h"
#include "core/mesh_io.h"
#include "solver/rig.h"
#include "solver/rig_file.h"

namespace boneless::cli {
namespace {

struct BakeArgs {
  std::string mesh, markers, output;
  double opt_level = 0.03;
  unsigned threads = 0;
};

Registration reg{{"bake", "bake a character's rig from a mesh and a marker map", [](CLI::App& sub) {
                    auto a = std::make_shared<BakeArgs>();
                    sub.add_option("mesh", a->mesh, "character mesh (.obj .ply .off .gltf .glb)")->required();
                    sub.add_option("--markers", a->markers, "marker map JSON {\"markers\": [{\"name\", \"vertex\"}]}")
                        ->required();
                    sub.add_option("-o,--output", a->output, "rig file to write")->required();
                    sub.add_option("--opt-level", a->opt_level,
                                   "size of the optimisation level as a fraction of the vertices (default 0.03)");
                    sub.add_option("--threads", a->threads, "bake threads (0 = all cores)");
                    return std::function<int()>([a] {
                      if (!(a->opt_level > 0.0 && a->opt_level <= 1.0))
                        throw InputError("", "--opt-level", "must be in (0, 1], got " + std::to_string(a->opt_level));
                      const Mesh mesh = read_mesh(a->mesh);
                      const MarkerMap map = read_marker_map(a->markers, mesh.vertex_count());
                      if (map.markers.empty()) throw InputError(a->markers, "", "the marker map has no markers");
                      std::vector<solver::MarkerBinding> bindings;
                      for (const MarkerMapEntry& m : map.markers) bindings.push_back({m.name, m.vertex});
                      solver::BakeOptions options;
                      options.opt_fraction = a->opt_level;
                      options.threads = a->threads;
                      ProgressBar bar("bake  ");
                      options.progress = [&](double f) {
                        if (f < 1.0) bar.update(f);  // done() prints the final 100 %
                      };
                      const solver::Rig rig = solver::bake_rig(mesh, bindings, options, a->markers);
                      bar.done();
                      const std::string bytes = solver::serialize_rig(rig);
                      solver::save_rig(rig, a->output);
                      std::printf("%s: %zu vertices (%zu welded), %zu markers, %zu levels, optimisation level %zu "
                                  "vertices, base %zu, %zu bytes (%.1f bytes/vertex)\n",
                                  a->output.c_str(), mesh.vertex_count(), rig.welded_positions.size(),
                                  rig.marker_count(), rig.hierarchy.levels.size(), rig.hierarchy.opt.size(),
                                  rig.hierarchy.base.size(), bytes.size(),
                                  double(bytes.size()) / double(mesh.vertex_count()));
                      return kExitOk;
                    });
                  }}};

}  // namespace
}  // namespace boneless::cli
