// `boneless inspect FILE [--json] [--frames A:B]`: what is in a mesh or mocap file.
// Meshes: counts, bounding box, topology of the welded connectivity (the geometry the solver
// sees); glTF also skins, joints and animations. C3D/BVH go to inspect_mocap.cpp.
#include <cctype>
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

namespace boneless::cli {
namespace {

struct InspectOptions {
  std::string file;
  bool json = false;
  std::string frames;
};

nlohmann::json vec_json(const Vec3f& v) { return {v.x(), v.y(), v.z()}; }

bool is_gltf(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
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
  j["animations"] = nlohmann::json::array();
  for (const GltfAnimation& a : asset.animations)
    j["animations"].push_back({{"name", a.name}, {"channels", a.channels.size()}, {"duration", a.duration()}});
  j["nodes"] = asset.nodes.size();
  j["warnings"] = asset.warnings;
}

nlohmann::json mesh_summary(const std::filesystem::path& path) {
  Mesh mesh = read_mesh(path);
  std::size_t dropped = 0;
  WeldedMesh welded = weld(mesh, 0.0f, &dropped);
  HalfedgeMesh he(welded.positions.size(), welded.triangles);
  const TopologyReport& r = he.report();
  BoundingBox box = bounding_box(mesh.positions);
  nlohmann::json j;
  j["format"] = "mesh";
  j["file"] = path.string();
  j["vertices"] = mesh.vertex_count();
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
  std::printf("  vertices %zu (welded %zu), triangles %zu%s%s\n", j["vertices"].get<std::size_t>(),
              j["welded_vertices"].get<std::size_t>(), j["triangles"].get<std::size_t>(),
              j["has_normals"].get<bool>() ? ", normals" : "", j["has_uvs"].get<bool>() ? ", UVs" : "");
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
    std::printf("  skins %zu, joints %zu, animations %zu\n", j["skins"].size(), j.value("joint_count", std::size_t(0)),
                j["animations"].size());
    for (const auto& a : j["animations"])
      std::printf("    animation '%s': %zu channels, %.3f s\n", a.value("name", std::string()).c_str(),
                  a.value("channels", std::size_t(0)), a.value("duration", 0.0));
  }
}

Registration reg{{"inspect", "Summarise a mesh (OBJ/PLY/OFF/glTF) or mocap clip (C3D/BVH)", [](CLI::App& sub) {
                    auto o = std::make_shared<InspectOptions>();
                    sub.add_option("file", o->file, "mesh or mocap file")->required();
                    sub.add_flag("--json", o->json, "machine-readable JSON on stdout");
                    sub.add_option("--frames", o->frames, "mocap only: frames A:B (0-based, B exclusive) in the JSON");
                    return std::function<int()>([o] {
                      std::filesystem::path path(o->file);
                      if (!std::filesystem::exists(path)) throw InputError(o->file, "", "no such file");
                      if (is_mocap_path(path)) return inspect_mocap(path, o->json, o->frames);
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
