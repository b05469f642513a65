// `boneless bake MESH --markers MAP.json -o RIG [--opt-level 0.03] [--group G | --all-groups]`:
// builds the mean-value hierarchy of a character (dissertation chapter 6) and writes the rig file.
#include <cstdio>
#include <filesystem>
#include <string>

#include "cli/command.h"
#include "cli/progress.h"
#include "core/error.h"
#include "core/marker_map.h"
#include "core/mesh_io.h"
#include "core/text_reader.h"
#include "solver/rig.h"
#include "solver/rig_file.h"

namespace boneless::cli {
namespace {

// A texture file beside the mesh goes into the rig too, so the rig plays textured wherever it
// is moved (the rig keeps only a path relative to the mesh otherwise). A missing or unreadable
// file is a warning: the character then draws untextured.
void embed_texture_file(Mesh& mesh, const std::filesystem::path& mesh_file) {
  const std::string& ref = mesh.base_color_texture;
  if (ref.empty() || !mesh.base_color_image.empty() || ref.rfind("embedded:", 0) == 0 || mesh.uvs.empty()) return;
  const std::filesystem::path file = mesh_file.parent_path() / ref;
  std::string bytes;
  std::string why = "empty file";
  try {
    bytes = detail::read_whole_file(file);
  } catch (const InputError& e) {
    why = e.reason();
  }
  if (bytes.empty()) {
    std::fprintf(stderr, "boneless: warning: %s: texture '%s' not readable (%s); the rig will draw untextured\n",
                 mesh_file.string().c_str(), file.string().c_str(), why.c_str());
    return;
  }
  mesh.base_color_image.assign(bytes.begin(), bytes.end());
}

struct BakeArgs {
  std::string mesh, markers, output, group;
  bool all_groups = false;
  double opt_level = 0.03;
  unsigned threads = 0;
};

// The face group to bake: --group, else a group named "body" (as `boneless map` maps onto),
// else none (the whole mesh). MakeHuman files carry helper geometry (tights, joint cubes)
// beside the body; baked with it, those parts have no marker and fly off with the nearest ones.
std::uint32_t group_to_bake(const Mesh& mesh, const BakeArgs& a) {
  if (a.all_groups) return kInvalidIndex;
  if (!a.group.empty()) {
    const std::uint32_t l = find_face_label(mesh, a.group);
    if (l == kInvalidIndex) throw InputError(a.mesh, "--group", "the mesh has no face group named '" + a.group + "'");
    return l;
  }
  return find_face_label(mesh, "body");
}

Registration reg{{"bake", "bake a character's rig from a mesh and a marker map", [](CLI::App& sub) {
                    auto a = std::make_shared<BakeArgs>();
                    sub.add_option("mesh", a->mesh, "character mesh (.obj .ply .off .gltf .glb)")->required();
                    sub.add_option("--markers", a->markers, "marker map JSON {\"markers\": [{\"name\", \"vertex\"}]}")
                        ->required();
                    sub.add_option("-o,--output", a->output, "rig file to write")->required();
                    sub.add_option("--opt-level", a->opt_level,
                                   "size of the optimisation level as a fraction of the vertices (default 0.03)");
                    sub.add_option("--threads", a->threads, "bake threads (0 = all cores)");
                    auto* group = sub.add_option("--group", a->group,
                                                 "bake only this face group (default: a group named 'body' when the mesh "
                                                 "has one); the rig's vertices are then that group's, in file order");
                    sub.add_flag("--all-groups", a->all_groups, "bake every face group, helpers included")->excludes(group);
                    return std::function<int()>([a] {
                      if (!(a->opt_level > 0.0 && a->opt_level <= 1.0))
                        throw InputError("", "--opt-level", "must be in (0, 1], got " + std::to_string(a->opt_level));
                      Mesh mesh = read_mesh(a->mesh);
                      embed_texture_file(mesh, a->mesh);
                      const MarkerMap map = read_marker_map(a->markers, mesh.vertex_count());
                      if (map.markers.empty()) throw InputError(a->markers, "", "the marker map has no markers");
                      std::vector<solver::MarkerBinding> bindings;
                      for (const MarkerMapEntry& m : map.markers) bindings.push_back({m.name, m.vertex});
                      if (const std::uint32_t group = group_to_bake(mesh, *a); group != kInvalidIndex) {
                        std::vector<std::uint32_t> part_to_file;
                        Mesh part = face_label_part(mesh, group, part_to_file);
                        std::vector<std::uint32_t> file_to_part(mesh.vertex_count(), kInvalidIndex);
                        for (std::uint32_t v = 0; v < part_to_file.size(); ++v) file_to_part[part_to_file[v]] = v;
                        const std::string& name = mesh.label_names[group];
                        for (solver::MarkerBinding& b : bindings) {
                          const std::uint32_t v = file_to_part[b.vertex];
                          if (v == kInvalidIndex)
                            throw InputError(a->markers, "marker '" + b.name + "'",
                                             "vertex " + std::to_string(b.vertex) + " is not on face group '" + name +
                                                 "' (--all-groups bakes the whole mesh)");
                          b.vertex = v;
                        }
                        std::printf("baking face group '%s': %zu of %zu vertices (--all-groups bakes them all)\n",
                                    name.c_str(), part.vertex_count(), mesh.vertex_count());
                        mesh = std::move(part);
                      }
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
