// `boneless generate SHAPE -o OUT [--vertices N]`: the procedural meshes of assets/shapes.h as
// files (the bundled default character, test shapes), optionally with a marker map of the
// humanoid's named landmarks.
#include <cstdio>
#include <memory>

#include "cli/command.h"
#include "core/error.h"
#include "meshio/marker_map.h"
#include "meshio/mesh_io.h"
#include "assets/shapes.h"

namespace boneless::cli {
namespace {

struct GenerateOptions {
  std::string shape;
  std::string output;
  std::size_t vertices = 50000;
  std::string markers;
};

Registration reg{{"generate", "Write a procedural mesh: humanoid, icosphere or capsule", [](CLI::App& sub) {
                    auto o = std::make_shared<GenerateOptions>();
                    sub.add_option("shape", o->shape, "humanoid | icosphere | capsule")
                        ->required()
                        ->check(CLI::IsMember({"humanoid", "icosphere", "capsule"}));
                    sub.add_option("-o,--output", o->output, "mesh file (.obj .ply .glb .gltf)")->required();
                    sub.add_option("--vertices", o->vertices, "approximate vertex count (humanoid: 5000..200000)");
                    sub.add_option("--markers", o->markers, "humanoid only: also write its landmark marker map (JSON)");
                    return std::function<int()>([o] {
                      Mesh mesh;
                      if (o->shape == "humanoid") {
                        if (o->vertices < 5000 || o->vertices > 200000)
                          throw InputError("--vertices", "", "the humanoid takes 5000 to 200000 vertices");
                        mesh = make_humanoid(o->vertices);
                      } else if (o->shape == "icosphere") {
                        int s = 0;
                        while (s < 9 && 10 * (std::size_t(1) << (2 * s)) + 2 < o->vertices) ++s;
                        mesh = make_icosphere(s);
                      } else {
                        int seg = std::max(8, int(std::sqrt(double(o->vertices))));
                        mesh = make_capsule(0.25f, 1.5f, seg, seg, seg / 4);
                      }
                      write_mesh(mesh, o->output);
                      std::fprintf(stderr, "wrote %s: %zu vertices, %zu triangles\n", o->output.c_str(),
                                   mesh.vertex_count(), mesh.triangle_count());
                      if (!o->markers.empty()) {
                        if (o->shape != "humanoid") throw InputError("--markers", "", "only the humanoid has landmarks");
                        MarkerMap map;
                        for (auto& [name, v] : humanoid_landmarks(mesh)) map.markers.push_back({name, v});
                        write_marker_map(map, o->markers);
                      }
                      return kExitOk;
                    });
                  }}};

}  // namespace
}  // namespace boneless::cli
