#include "pipeline/bake.h"

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/text_reader.h"
#include "meshio/marker_map.h"
#include "meshio/mesh_io.h"
#include "meshio/obj_io.h"
#include "solver/rig_file.h"

namespace boneless::pipeline {
namespace {

// A texture file beside the mesh goes into the rig too, so the rig plays textured wherever it
// is moved (the rig keeps only a path relative to the mesh otherwise). A missing or unreadable
// file is a warning: the character then draws untextured.
void embed_texture_file(Mesh& mesh, const std::filesystem::path& mesh_file, std::vector<std::string>& warnings) {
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
    warnings.push_back(mesh_file.string() + ": texture '" + file.string() + "' not readable (" + why +
                       "); the rig will draw untextured");
    return;
  }
  mesh.base_color_image.assign(bytes.begin(), bytes.end());
}

std::uint32_t group_to_bake(const Mesh& mesh, const BakeRequest& r) {
  if (r.all_groups) return kInvalidIndex;
  if (!r.group.empty()) {
    const std::uint32_t l = find_face_label(mesh, r.group);
    if (l == kInvalidIndex) throw InputError(r.mesh.string(), "--group", "the mesh has no face group named '" + r.group + "'");
    return l;
  }
  return find_face_label(mesh, "body");
}

// Cuts `mesh` down to face group `group` and moves the markers' vertex ids onto the part.
void keep_group(Mesh& mesh, std::uint32_t group, std::vector<MarkerBinding>& markers, const std::string& map_file) {
  std::vector<std::uint32_t> part_to_file;
  Mesh part = face_label_part(mesh, group, part_to_file);
  std::vector<std::uint32_t> file_to_part(mesh.vertex_count(), kInvalidIndex);
  for (std::uint32_t v = 0; v < part_to_file.size(); ++v) file_to_part[part_to_file[v]] = v;
  const std::string& name = mesh.label_names[group];
  for (MarkerBinding& b : markers) {
    const std::uint32_t v = file_to_part[b.file_vertex];
    if (v == kInvalidIndex)
      throw InputError(map_file, "marker '" + b.name + "'",
                       "vertex " + std::to_string(b.file_vertex) + " is not on face group '" + name +
                           "' (--all-groups bakes the whole mesh)");
    b.file_vertex = v;
  }
  mesh = std::move(part);
}

}  // namespace

BakeResult bake(const BakeRequest& request) {
  if (!(request.opt_level > 0.0 && request.opt_level <= 1.0))
    throw InputError("", "--opt-level", "must be in (0, 1], got " + std::to_string(request.opt_level));
  BakeResult result;
  // An OBJ's `v` records, which corners split by UV outnumber: a bad marker id's error counts both.
  MeshFileStats stats;
  const bool obj = detail::to_lower(request.mesh.extension().string()) == ".obj";
  Mesh mesh = obj ? read_obj(request.mesh, &stats) : read_mesh(request.mesh);
  result.file_vertices = mesh.vertex_count();
  embed_texture_file(mesh, request.mesh, result.warnings);
  MarkerMap map = read_marker_map(request.markers, mesh.vertex_count(),
                                  obj ? std::optional<std::size_t>(stats.file_vertices) : std::nullopt);
  if (map.markers.empty()) throw InputError(request.markers.string(), "", "the marker map has no markers");
  if (const std::uint32_t group = group_to_bake(mesh, request); group != kInvalidIndex) {
    result.group = mesh.label_names[group];
    keep_group(mesh, group, map.markers, request.markers.string());
  }
  solver::BakeOptions options;
  options.opt_fraction = request.opt_level;
  options.threads = request.threads;
  options.progress = request.progress;
  result.rig = solver::bake_rig(mesh, map.markers, options, request.markers.string());
  result.rig.mesh_up = map.mesh_up;
  result.rig.align_frame = map.align_frame;
  const std::string bytes = solver::serialize_rig(result.rig);
  write_file_atomically(request.output, bytes);
  result.bytes = bytes.size();
  return result;
}

}  // namespace boneless::pipeline
