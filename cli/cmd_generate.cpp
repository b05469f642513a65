// `boneless generate SHAPE -o OUT [--vertices N]`: the procedural meshes of assets/shapes.h as
// files (the bundled default character, test shapes), optionally with a marker map of the
// humanoid's named landmarks. `boneless generate subdivide IN -o OUT --times N`: a mesh file made
// finer by 1-to-4 midpoint subdivision (benchmark sizes from a real character), keeping its
// vertex ids (a marker map of IN works on OUT), face groups, UVs and normals.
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
  std::string input;
  int times = 1;
};

// subdivide_midpoint carries positions and triangles; output triangle 4f + k comes from input
// triangle f ({a, ab, ca}, {b, bc, ab}, {c, ca, bc}, {ab, bc, ca}), so each midpoint's UV and
// normal is the mean of its edge's ends, and each child keeps its parent's face group.
Mesh subdivide_keeping_attributes(const Mesh& in) {
  Mesh out = subdivide_midpoint(in);
  if (!in.face_labels.empty()) {
    out.face_labels.resize(out.triangles.size());
    for (std::size_t f = 0; f < out.triangles.size(); ++f) out.face_labels[f] = in.face_labels[f / 4];
    out.label_names = in.label_names;
  }
  if (in.has_uvs()) out.uvs.assign(out.positions.size(), Vec2f::Zero());
  if (in.has_normals()) out.normals.assign(out.positions.size(), Vec3f::Zero());
  for (std::size_t f = 0; f < in.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      // The midpoint between corners k and k + 1 is output triangle 4f + k's second corner.
      const std::uint32_t a = in.triangles[f][k], b = in.triangles[f][(k + 1) % 3];
      const std::uint32_t m = out.triangles[4 * f + k][1];
      if (in.has_uvs()) out.uvs[m] = 0.5f * (in.uvs[a] + in.uvs[b]);
      if (in.has_normals()) {
        const Vec3f nm = in.normals[a] + in.normals[b];
        out.normals[m] = nm.squaredNorm() > 0 ? Vec3f(nm.normalized()) : in.normals[a];
      }
    }
  // The input's vertices keep their ids and attributes.
  for (std::size_t v = 0; v < in.vertex_count(); ++v) {
    if (in.has_uvs()) out.uvs[v] = in.uvs[v];
    if (in.has_normals()) out.normals[v] = in.normals[v];
  }
  return out;
}

Registration reg{{"generate", "Write a procedural mesh (humanoid, icosphere, capsule) or a subdivided mesh file", [](CLI::App& sub) {
                    auto o = std::make_shared<GenerateOptions>();
                    sub.add_option("shape", o->shape, "humanoid | icosphere | capsule | subdivide")
                        ->required()
                        ->check(CLI::IsMember({"humanoid", "icosphere", "capsule", "subdivide"}));
                    sub.add_option("input", o->input, "subdivide: the mesh file to subdivide");
                    sub.add_option("--times", o->times, "subdivide: 1-to-4 midpoint subdivisions, 1 to 4 (each x4 triangles)");
                    sub.add_option("-o,--output", o->output, "mesh file (.obj .ply .glb .gltf)")->required();
                    sub.add_option("--vertices", o->vertices, "approximate vertex count (humanoid: 5000..200000)");
                    sub.add_option("--markers", o->markers, "humanoid only: also write its landmark marker map (JSON)");
                    return std::function<int()>([o] {
                      Mesh mesh;
                      if (o->shape != "subdivide" && !o->input.empty())
                        throw InputError(o->input, "", "only `generate subdivide` reads a mesh file");
                      if (o->shape == "subdivide") {
                        if (o->input.empty()) throw InputError("subdivide", "", "give the mesh file: generate subdivide IN -o OUT");
                        if (o->times < 1 || o->times > 4) throw InputError("--times", "", "expected 1 to 4");
                        if (!o->markers.empty()) throw InputError("--markers", "", "subdivide keeps vertex ids: use IN's marker map as it is");
                        mesh = read_mesh(o->input);
                        const std::size_t in_vertices = mesh.vertex_count();
                        for (int k = 0; k < o->times; ++k) mesh = subdivide_keeping_attributes(mesh);
                        mesh.base_color_texture.clear();  // a relative texture path need not hold at OUT
                        mesh.base_color_image.clear();
                        std::fprintf(stderr, "vertices 0..%zu are %s's own (its marker map works unchanged)\n", in_vertices - 1,
                                     o->input.c_str());
                      } else if (o->shape == "humanoid") {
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
