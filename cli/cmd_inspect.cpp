// `boneless inspect FILE [--json] [--frames A:B]`: what is in a mesh, rig or mocap file.
// Meshes: counts, bounding box, topology of the welded connectivity (the geometry the solver
// sees); `vertices` counts the file's own vertex records (OBJ `v` lines), `render_vertices` the
// vertices after splitting at UV/normal seams (what a rig and every output have); glTF also
// meshes, primitives, instances, skins, joints and animations. Rigs: version, vertices, markers,
// levels, the optimisation level, up axis, alignment frame, texture. C3D/BVH go to inspect_mocap.cpp.
#include <cctype>
#include <fstream>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "core/error.h"
#include "meshio/gltf_io.h"
#include "core/halfedge.h"
#include "core/mesh.h"
#include "meshio/mesh_io.h"
#include "cli/inspect_mocap.h"
#include "meshio/obj_io.h"
#include "meshio/ply_io.h"
#include "meshio/off_io.h"
#include "solver/rig.h"
#include "solver/rig_file.h"

namespace boneless::cli {
namespace {

struct InspectOptions {
  std::string file;
  bool json = false;
  std::string frames;
};

nlohmann::json vec_json(const Vec3f& v) { return {v.x(), v.y(), v.z()}; }

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

bool is_gltf(const std::filesystem::path& path) {
  const std::string ext = lower_extension(path);
  return ext == ".gltf" || ext == ".glb";
}

// Skins, joints and animations: what later stages (accuracy ground truth) read from glTF.
void add_gltf_summary(const GltfAsset& asset, nlohmann::json& j) {
  j["skins"] = nlohmann::json::array();
  std::size_t joints = 0;
  for (const GltfSkin& skin : asset.skins) {
    nlohmann::json names = nlohmann::json::array();
    for (int n : skin.joints) names.push_back(n >= 0 && n < int(asset.nodes.size()) ? asset.nodes[n].name : "");
    j["skins"].push_back({{"name", skin.name}, {"joints", names}});
    joints += skin.joints.size();
  }
  j["joint_count"] = joints;
  j["skinned_vertices"] = asset.joints.size();
  // What was read: every mesh instance of the default scene.
  j["meshes_read"] = asset.meshes_read;
  j["primitives_read"] = asset.primitives_read;
  j["skins_read"] = asset.skins_read;
  j["instances"] = nlohmann::json::array();
  for (const GltfMeshInstance& inst : asset.instances) {
    const std::string node = inst.node >= 0 ? asset.nodes[std::size_t(inst.node)].name : "";
    std::size_t draco = 0;
    for (const GltfPrimitiveRange& p : inst.primitives) draco += p.draco;
    j["instances"].push_back({{"node", inst.node}, {"node_name", node}, {"mesh", inst.mesh}, {"skin", inst.skin},
                              {"vertices", inst.vertex_count}, {"primitives", inst.primitives.size()},
                              {"draco_primitives", draco}});
  }
  j["materials"] = nlohmann::json::array();
  for (const GltfMaterial& m : asset.materials)
    j["materials"].push_back({{"name", m.name}, {"base_color_texture", m.base_color_texture}});
  j["animations"] = nlohmann::json::array();
  for (const GltfAnimation& a : asset.animations)
    j["animations"].push_back({{"name", a.name}, {"channels", a.channels.size()}, {"duration", a.duration()}});
  j["nodes"] = asset.nodes.size();
  j["warnings"] = asset.warnings;
}

// The mesh and what its file held (vertex records before seams were split).
Mesh read_with_stats(const std::filesystem::path& path, MeshFileStats& stats) {
  const std::string ext = lower_extension(path);
  if (ext == ".obj") return read_obj(path, &stats);
  if (ext == ".ply") return read_ply(path, &stats);
  if (ext == ".off") return read_off(path, &stats);
  Mesh mesh = read_mesh(path);
  stats.set_identity_vertex_map(mesh.vertex_count());
  return mesh;
}

nlohmann::json mesh_summary(const std::filesystem::path& path) {
  MeshFileStats stats;
  Mesh mesh = read_with_stats(path, stats);
  std::size_t dropped = 0;
  WeldedMesh welded = weld(mesh, 0.0f, &dropped);
  HalfedgeMesh he(welded.positions.size(), welded.triangles);
  const TopologyReport& r = he.report();
  BoundingBox box = bounding_box(mesh.positions);
  nlohmann::json j;
  j["format"] = "mesh";
  j["file"] = path.string();
  j["vertices"] = stats.file_vertices;
  j["render_vertices"] = mesh.vertex_count();
  j["triangles"] = mesh.triangle_count();
  j["welded_vertices"] = welded.positions.size();
  j["welded_away_triangles"] = dropped;
  j["has_normals"] = mesh.has_normals();
  j["has_uvs"] = mesh.has_uvs();
  j["base_color_texture"] = mesh.base_color_texture;
  j["groups"] = mesh.label_names;
  j["bbox"] = {{"min", box.empty() ? nlohmann::json(nullptr) : vec_json(box.min)},
               {"max", box.empty() ? nlohmann::json(nullptr) : vec_json(box.max)},
               {"diagonal", box.diagonal()}};
  j["edges"] = r.edges;
  j["manifold"] = r.is_manifold();
  j["non_manifold_edges"] = r.non_manifold_edges;
  j["non_manifold_vertices"] = r.non_manifold_vertices;
  j["oriented"] = r.is_oriented();
  j["orientation_conflicts"] = r.orientation_conflicts;
  j["closed"] = r.is_closed();
  j["boundary_loops"] = r.boundary_loops;
  j["boundary_edges"] = r.boundary_edges;
  j["components"] = r.components;
  j["unreferenced_vertices"] = r.unreferenced_vertices;
  j["euler_characteristic"] = r.euler_characteristic;
  j["genus"] = r.genus ? nlohmann::json(*r.genus) : nlohmann::json(nullptr);
  if (is_gltf(path)) add_gltf_summary(read_gltf(path), j);
  return j;
}

void print_mesh_summary(const nlohmann::json& j) {
  std::printf("%s\n", j["file"].get<std::string>().c_str());
  const std::size_t vertices = j["vertices"].get<std::size_t>(), render = j["render_vertices"].get<std::size_t>();
  if (render != vertices)
    std::printf("  vertices %zu (%zu render vertices split at seams, welded %zu), triangles %zu%s%s\n", vertices, render,
                j["welded_vertices"].get<std::size_t>(), j["triangles"].get<std::size_t>(),
                j["has_normals"].get<bool>() ? ", normals" : "", j["has_uvs"].get<bool>() ? ", UVs" : "");
  else
    std::printf("  vertices %zu (welded %zu), triangles %zu%s%s\n", vertices, j["welded_vertices"].get<std::size_t>(),
                j["triangles"].get<std::size_t>(), j["has_normals"].get<bool>() ? ", normals" : "",
                j["has_uvs"].get<bool>() ? ", UVs" : "");
  if (!j["bbox"]["min"].is_null())
    std::printf("  bbox [%g, %g, %g] .. [%g, %g, %g], diagonal %g\n", j["bbox"]["min"][0].get<double>(),
                j["bbox"]["min"][1].get<double>(), j["bbox"]["min"][2].get<double>(),
                j["bbox"]["max"][0].get<double>(), j["bbox"]["max"][1].get<double>(),
                j["bbox"]["max"][2].get<double>(), j["bbox"]["diagonal"].get<double>());
  std::printf("  %s, %s, %s\n", j["manifold"].get<bool>() ? "manifold" : "NON-MANIFOLD",
              j["oriented"].get<bool>() ? "consistently oriented" : "orientation conflicts",
              j["closed"].get<bool>() ? "closed" : "open");
  if (!j["manifold"].get<bool>())
    std::printf("  non-manifold edges %zu, vertices %zu\n", j["non_manifold_edges"].get<std::size_t>(),
                j["non_manifold_vertices"].get<std::size_t>());
  std::printf("  boundary loops %zu (%zu edges), components %zu, unreferenced vertices %zu\n",
              j["boundary_loops"].get<std::size_t>(), j["boundary_edges"].get<std::size_t>(),
              j["components"].get<std::size_t>(), j["unreferenced_vertices"].get<std::size_t>());
  if (j["genus"].is_null())
    std::printf("  Euler characteristic %ld, genus n/a (more than one component, or not manifold)\n",
                j["euler_characteristic"].get<long>());
  else
    std::printf("  Euler characteristic %ld, genus %ld\n", j["euler_characteristic"].get<long>(),
                j["genus"].get<long>());
  if (!j["groups"].empty()) std::printf("  groups %zu\n", j["groups"].size());
  if (!j["base_color_texture"].get<std::string>().empty())
    std::printf("  base colour texture %s\n", j["base_color_texture"].get<std::string>().c_str());
  if (j.contains("skins")) {
    std::printf("  read %d mesh(es) in %zu instance(s), %d primitive(s), %d skin(s)\n", j["meshes_read"].get<int>(),
                j["instances"].size(), j["primitives_read"].get<int>(), j["skins_read"].get<int>());
    for (const auto& in : j["instances"])
      std::printf("    node '%s': mesh %d, %zu vertices, %zu primitive(s)%s%s\n", in["node_name"].get<std::string>().c_str(),
                  in["mesh"].get<int>(), in["vertices"].get<std::size_t>(), in["primitives"].get<std::size_t>(),
                  in["skin"].get<int>() >= 0 ? (", skin " + std::to_string(in["skin"].get<int>())).c_str() : "",
                  in["draco_primitives"].get<std::size_t>() ? ", Draco" : "");
    std::printf("  skins %zu, joints %zu, animations %zu, materials %zu\n", j["skins"].size(),
                j.value("joint_count", std::size_t(0)), j["animations"].size(), j["materials"].size());
    for (const auto& a : j["animations"])
      std::printf("    animation '%s': %zu channels, %.3f s\n", a.value("name", std::string()).c_str(),
                  a.value("channels", std::size_t(0)), a.value("duration", 0.0));
  }
}

bool is_rig(const std::filesystem::path& path) { return lower_extension(path) == ".rig"; }

// What a baked rig holds (see solver/rig_file.h).
nlohmann::json rig_summary(const std::filesystem::path& path) {
  const solver::Rig rig = solver::load_rig(path);  // validates the whole file first
  std::ifstream in(path, std::ios::binary);
  char head[12] = {};
  in.read(head, sizeof head);
  std::uint32_t version = 0;
  for (int i = 0; i < 4; ++i) version |= std::uint32_t(static_cast<unsigned char>(head[8 + i])) << (8 * i);
  const solver::Hierarchy& h = rig.hierarchy;
  const BoundingBox box = bounding_box(rig.mesh.positions);
  nlohmann::json j;
  j["format"] = "rig";
  j["file"] = path.string();
  j["version"] = version;
  j["render_vertices"] = rig.mesh.vertex_count();
  j["welded_vertices"] = rig.welded_positions.size();
  j["triangles"] = rig.mesh.triangle_count();
  j["markers"] = rig.marker_count();
  j["marker_names"] = nlohmann::json::array();
  for (const MarkerBinding& m : rig.markers) j["marker_names"].push_back(m.name);
  j["levels"] = h.levels.size();
  j["optimisation_level"] = {{"vertices", h.opt.size()}, {"levels_below", h.opt_level},
                             {"fraction", rig.welded_positions.empty() ? 0.0 : double(h.opt.size()) / double(rig.welded_positions.size())},
                             {"requested_fraction", rig.opt_fraction}};
  j["base_vertices"] = h.base.size();
  j["bbox"] = {{"min", vec_json(box.min)}, {"max", vec_json(box.max)}, {"diagonal", rig.diagonal}};
  // From the marker map at bake time (rig version 3); null when the map stated none.
  j["up_axis"] = rig.mesh_up ? nlohmann::json(to_string(*rig.mesh_up)) : nlohmann::json(nullptr);
  j["alignment_frame"] = rig.align_frame ? nlohmann::json(*rig.align_frame) : nlohmann::json(nullptr);
  j["has_uvs"] = rig.mesh.has_uvs();
  j["base_color_texture"] = rig.mesh.base_color_texture;
  j["embedded_image_bytes"] = rig.mesh.base_color_image.size();
  return j;
}

void print_rig_summary(const nlohmann::json& j) {
  std::printf("%s\n", j["file"].get<std::string>().c_str());
  std::printf("  rig version %u: %zu vertices (welded %zu), %zu triangles, %zu markers\n", j["version"].get<unsigned>(),
              j["render_vertices"].get<std::size_t>(), j["welded_vertices"].get<std::size_t>(),
              j["triangles"].get<std::size_t>(), j["markers"].get<std::size_t>());
  const auto& o = j["optimisation_level"];
  std::printf("  %zu levels; optimisation level %zu vertices (%.1f %% of the welded, %.1f %% asked), %zu base vertices\n",
              j["levels"].get<std::size_t>(), o["vertices"].get<std::size_t>(), 100.0 * o["fraction"].get<double>(),
              100.0 * o["requested_fraction"].get<double>(), j["base_vertices"].get<std::size_t>());
  std::printf("  bbox diagonal %g; mesh up %s; aligned on clip frame %s\n", j["bbox"]["diagonal"].get<double>(),
              j["up_axis"].is_null() ? "+Y (not stated)" : j["up_axis"].get<std::string>().c_str(),
              j["alignment_frame"].is_null() ? "(the clip's first complete frame)"
                                             : std::to_string(j["alignment_frame"].get<long long>()).c_str());
  const std::string tex = j["base_color_texture"].get<std::string>();
  const std::size_t bytes = j["embedded_image_bytes"].get<std::size_t>();
  if (bytes) std::printf("  texture: embedded image, %zu bytes%s\n", bytes, j["has_uvs"].get<bool>() ? ", UVs" : "");
  else if (!tex.empty()) std::printf("  texture: %s%s\n", tex.c_str(), j["has_uvs"].get<bool>() ? ", UVs" : "");
  else std::printf("  no texture%s\n", j["has_uvs"].get<bool>() ? " (UVs present)" : "");
  std::string names;
  for (const auto& n : j["marker_names"]) names += (names.empty() ? "" : " ") + n.get<std::string>();
  std::printf("  markers: %s\n", names.c_str());
}

Registration reg{{"inspect", "Summarise a mesh (OBJ/PLY/OFF/glTF), rig or mocap clip (C3D/BVH)", [](CLI::App& sub) {
                    auto o = std::make_shared<InspectOptions>();
                    sub.add_option("file", o->file, "mesh or mocap file")->required();
                    sub.add_flag("--json", o->json, "machine-readable JSON on stdout");
                    sub.add_option("--frames", o->frames, "mocap only: frames A:B (0-based, B exclusive) in the JSON");
                    return std::function<int()>([o] {
                      std::filesystem::path path(o->file);
                      if (!std::filesystem::exists(path)) throw InputError(o->file, "", "no such file");
                      if (is_mocap_path(path)) return inspect_mocap(path, o->json, o->frames);
                      if (is_rig(path)) {
                        const nlohmann::json j = rig_summary(path);
                        if (o->json) std::cout << j.dump(2) << "\n";
                        else print_rig_summary(j);
                        return kExitOk;
                      }
                      nlohmann::json j = mesh_summary(path);
                      if (o->json)
                        std::cout << j.dump(2) << "\n";
                      else
                        print_mesh_summary(j);
                      return kExitOk;
                    });
                  }}};

}  // namespace
}  // namespace boneless::cli
