// `boneless bake MESH --markers MAP.json -o RIG [--opt-level 0.03] [--group G | --all-groups]`:
// builds the mean-value hierarchy of a character (dissertation chapter 6) and writes the rig file.
#include <cstdio>
#include <string>

#include "cli/command.h"
#include "cli/progress.h"
#include "pipeline/bake.h"

namespace boneless::cli {
namespace {

Registration reg{{"bake", "bake a character's rig from a mesh and a marker map", [](CLI::App& sub) {
                    auto r = std::make_shared<pipeline::BakeRequest>();
                    sub.add_option("mesh", r->mesh, "character mesh (.obj .ply .off .gltf .glb)")->required();
                    sub.add_option("--markers", r->markers, "marker map JSON {\"markers\": [{\"name\", \"vertex\"}]}")
                        ->required();
                    sub.add_option("-o,--output", r->output, "rig file to write")->required();
                    sub.add_option("--opt-level", r->opt_level,
                                   "size of the optimisation level as a fraction of the vertices (default 0.03)");
                    sub.add_option("--threads", r->threads, "bake threads (0 = all cores)");
                    auto* group = sub.add_option("--group", r->group,
                                                 "bake only this face group (default: a group named 'body' when the mesh "
                                                 "has one); the rig's vertices are then that group's, in file order");
                    sub.add_flag("--all-groups", r->all_groups, "bake every face group, helpers included")->excludes(group);
                    return std::function<int()>([r] {
                      ProgressBar bar("bake  ");
                      r->progress = [&](double f) {
                        if (f < 1.0) bar.update(f);  // done() prints the final 100 %
                      };
                      const pipeline::BakeResult b = pipeline::bake(*r);
                      bar.done();
                      for (const std::string& w : b.warnings) std::fprintf(stderr, "boneless: warning: %s\n", w.c_str());
                      const solver::Rig& rig = b.rig;
                      if (!b.group.empty())
                        std::printf("baking face group '%s': %zu of %zu vertices (--all-groups bakes them all)\n",
                                    b.group.c_str(), rig.mesh.vertex_count(), b.file_vertices);
                      std::printf("%s: %zu vertices (%zu welded), %zu markers, %zu levels, optimisation level %zu "
                                  "vertices, base %zu, %zu bytes (%.1f bytes/vertex)\n",
                                  r->output.string().c_str(), rig.mesh.vertex_count(), rig.welded_positions.size(),
                                  rig.marker_count(), rig.hierarchy.levels.size(), rig.hierarchy.opt.size(),
                                  rig.hierarchy.base.size(), b.bytes, double(b.bytes) / double(rig.mesh.vertex_count()));
                      return kExitOk;
                    });
                  }}};

}  // namespace
}  // namespace boneless::cli
