// `boneless markers suggest MESH --count K -o MAP.json`: well-spread marker vertices for a mesh
// (offline/markers/marker_suggest.h), written as a marker map (meshio/marker_map.h) named M01, M02, ...
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli/command.h"
#include "core/error.h"
#include "meshio/marker_map.h"
#include "meshio/mesh_io.h"
#include "offline/markers/marker_suggest.h"

namespace boneless::cli {
namespace {

struct MarkersOptions {
  std::string mesh;
  std::size_t count = 40;
  std::string output;
  double extremity = 1.0, curvature = 0.5;
};

Registration reg{{"markers", "marker-map tools: `markers suggest MESH --count K -o MAP.json`", [](CLI::App& sub) {
                    auto o = std::make_shared<MarkersOptions>();
                    sub.require_subcommand(1);
                    CLI::App* suggest = sub.add_subcommand("suggest", "well-spread marker vertices (farthest-point sampling)");
                    suggest->add_option("mesh", o->mesh, "mesh file (OBJ, PLY, OFF, glTF)")->required();
                    suggest->add_option("--count,-k", o->count, "number of markers (default 40)");
                    suggest->add_option("-o,--output", o->output, "marker map JSON to write")->required();
                    suggest->add_option("--extremity-weight", o->extremity, "bias toward extremities (default 1)");
                    suggest->add_option("--curvature-weight", o->curvature, "bias toward curved regions (default 0.5)");
                    return std::function<int()>([o] {
                      const Mesh mesh = read_mesh(o->mesh);
                      markers::SuggestOptions opt;
                      opt.count = o->count;
                      opt.extremity_weight = o->extremity;
                      opt.curvature_weight = o->curvature;
                      if (!(opt.extremity_weight >= 0 && opt.curvature_weight >= 0))
                        throw InputError("", "", "weights must be non-negative");
                      std::vector<std::uint32_t> ids;
                      try {
                        ids = markers::suggest_markers(mesh, opt);
                      } catch (const InputError& e) {
                        throw InputError(o->mesh, "", e.reason());
                      }
                      const auto names = markers::suggested_marker_names(ids.size());
                      MarkerMap map;
                      for (std::size_t k = 0; k < ids.size(); ++k) map.markers.push_back({names[k], ids[k]});
                      write_marker_map(map, o->output);
                      std::printf("%zu markers on %s (%zu vertices) -> %s\n", ids.size(), o->mesh.c_str(),
                                  mesh.vertex_count(), o->output.c_str());
                      return kExitOk;
                    });
                  }}};

}  // namespace
}  // namespace boneless::cli
