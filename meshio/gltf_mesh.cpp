// glTF mesh instances: every node with a mesh in the default scene, merged into one Mesh with a
// map back to (mesh, primitive, vertex), the skins' joints combined into one table, Draco-
// compressed primitives decoded with the Draco library (KHR_draco_mesh_compression). glTF 2.0
// specification 3.7 (meshes), 3.7.3 (skins: a skinned mesh's node transform is ignored).
#include <draco/compression/decode.h>

#include <Eigen/Dense>
#include <set>

#include "meshio/gltf_reader_internal.h"
#include "meshio/triangulate.h"

namespace boneless::detail {
namespace {

// Index of the image behind a material's base colour, or -1.
int base_color_image_index(const tinygltf::Model& m, int material) {
  if (material < 0 || std::size_t(material) >= m.materials.size()) return -1;
  const int tex = m.materials[std::size_t(material)].pbrMetallicRoughness.baseColorTexture.index;
  if (tex < 0 || std::size_t(tex) >= m.textures.size()) return -1;
  const int img = m.textures[std::size_t(tex)].source;
  return img < 0 || std::size_t(img) >= m.images.size() ? -1 : img;
}

// Image reference for a material's base colour: URI, or "embedded:<n>".
std::string texture_reference(const tinygltf::Model& m, int material) {
  const int img = base_color_image_index(m, material);
  if (img < 0) return {};
  const tinygltf::Image& image = m.images[std::size_t(img)];
  if (image.bufferView >= 0 || image.uri.empty() || image.uri.rfind("data:", 0) == 0)
    return "embedded:" + std::to_string(img);
  return image.uri;
}

// The encoded bytes (PNG/JPEG as the file stores them) of image `img` when it lives inside the
// file: a bufferView (bounds checked here) or a data: URI. Empty for an external image.
std::vector<std::uint8_t> embedded_image_bytes(const Reader& r, int img) {
  const tinygltf::Model& m = r.model;
  const tinygltf::Image& image = m.images[std::size_t(img)];
  const std::string where = "image " + std::to_string(img);
  if (image.bufferView < 0) return {image.image.begin(), image.image.end()};  // data: URI (or external: empty)
  if (std::size_t(image.bufferView) >= m.bufferViews.size())
    r.fail(where, "refers to bufferView " + std::to_string(image.bufferView) + " but the file has " +
                      std::to_string(m.bufferViews.size()));
  const tinygltf::BufferView& bv = m.bufferViews[std::size_t(image.bufferView)];
  if (bv.buffer < 0 || std::size_t(bv.buffer) >= m.buffers.size())
    r.fail(where, "its bufferView " + std::to_string(image.bufferView) + " refers to a missing buffer");
  const tinygltf::Buffer& buf = m.buffers[std::size_t(bv.buffer)];
  if (bv.byteLength == 0) r.fail(where, "its bufferView " + std::to_string(image.bufferView) + " is empty");
  if (std::uint64_t(bv.byteOffset) + bv.byteLength > buf.data.size())
    r.fail(where, "bufferView " + std::to_string(image.bufferView) + " (bytes " + std::to_string(bv.byteOffset) + ".." +
                      std::to_string(bv.byteOffset + bv.byteLength) + ") lies outside buffer " +
                      std::to_string(bv.buffer) + " of " + std::to_string(buf.data.size()) + " bytes");
  const auto* begin = buf.data.data() + bv.byteOffset;
  return {begin, begin + bv.byteLength};
}


// One primitive's attributes, from accessors or from a Draco stream.
struct PrimitiveData {
  std::size_t n = 0;
  std::vector<float> pos, nor, uv, w;
  std::vector<std::uint32_t> joints, idx;
  bool has_nor = false, has_uv = false, has_skin = false, indexed = false;
};

int attribute(const tinygltf::Primitive& p, const char* name) {
  auto it = p.attributes.find(name);
  return it == p.attributes.end() ? -1 : it->second;
}

PrimitiveData accessor_data(const Reader& r, const tinygltf::Primitive& p, const std::string& where) {
  PrimitiveData d;
  if (attribute(p, "POSITION") < 0) r.fail(where, "primitive has no POSITION attribute");
  d.pos = r.floats(attribute(p, "POSITION"), 3, "POSITION");
  d.n = d.pos.size() / 3;
  auto check_count = [&](const std::vector<float>& v, int comps, const char* name) {
    if (v.size() != d.n * std::size_t(comps))
      r.fail(where, std::string(name) + " has " + std::to_string(v.size() / std::size_t(comps)) +
                        " elements but POSITION has " + std::to_string(d.n));
  };
  if ((d.has_nor = attribute(p, "NORMAL") >= 0)) {
    d.nor = r.floats(attribute(p, "NORMAL"), 3, "NORMAL");
    check_count(d.nor, 3, "NORMAL");
  }
  if ((d.has_uv = attribute(p, "TEXCOORD_0") >= 0)) {
    d.uv = r.floats(attribute(p, "TEXCOORD_0"), 2, "TEXCOORD_0");
    check_count(d.uv, 2, "TEXCOORD_0");
  }
  if ((d.has_skin = attribute(p, "JOINTS_0") >= 0 && attribute(p, "WEIGHTS_0") >= 0)) {
    d.joints = r.uints(attribute(p, "JOINTS_0"), 4, "JOINTS_0");
    d.w = r.floats(attribute(p, "WEIGHTS_0"), 4, "WEIGHTS_0");
    if (d.joints.size() != 4 * d.n) r.fail(where, "JOINTS_0 count differs from POSITION count");
    check_count(d.w, 4, "WEIGHTS_0");
  }
  if ((d.indexed = p.indices >= 0)) d.idx = r.uints(p.indices, 1, "indices");
  return d;
}

PrimitiveData draco_data(const Reader& r, const DracoPrimitive& dp, const tinygltf::Primitive& p, const std::string& where) {
  const tinygltf::Model& m = r.model;
  if (dp.buffer_view < 0 || std::size_t(dp.buffer_view) >= m.bufferViews.size())
    r.fail(where, "KHR_draco_mesh_compression refers to bufferView " + std::to_string(dp.buffer_view) +
                      " but the file has " + std::to_string(m.bufferViews.size()));
  const tinygltf::BufferView& bv = m.bufferViews[std::size_t(dp.buffer_view)];
  if (bv.buffer < 0 || std::size_t(bv.buffer) >= m.buffers.size() ||
      std::uint64_t(bv.byteOffset) + bv.byteLength > m.buffers[std::size_t(bv.buffer)].data.size())
    r.fail(where, "the Draco bufferView " + std::to_string(dp.buffer_view) + " lies outside its buffer");
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(m.buffers[std::size_t(bv.buffer)].data.data() + bv.byteOffset), bv.byteLength);
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded.ok()) r.fail(where, "KHR_draco_mesh_compression stream does not decode: " + decoded.status().error_msg_string());
  const std::unique_ptr<draco::Mesh> dm = std::move(decoded).value();
  PrimitiveData d;
  d.n = dm->num_points();
  auto read = [&](const char* name, int comps, auto& out) -> bool {
    auto it = dp.attributes.find(name);
    if (it == dp.attributes.end()) return false;
    const draco::PointAttribute* a = dm->GetAttributeByUniqueId(std::uint32_t(it->second));
    if (!a) r.fail(where, std::string("Draco stream has no attribute ") + std::to_string(it->second) + " for " + name);
    if (a->num_components() != comps)
      r.fail(where, std::string("Draco ") + name + " has " + std::to_string(a->num_components()) + " components, not " +
                        std::to_string(comps));
    out.resize(d.n * std::size_t(comps));
    for (std::size_t i = 0; i < d.n; ++i)
      if (!a->ConvertValue(a->mapped_index(draco::PointIndex(std::uint32_t(i))), std::int8_t(comps), &out[i * std::size_t(comps)]))
        r.fail(where, std::string("Draco ") + name + " value " + std::to_string(i) + " cannot be converted");
    return true;
  };
  if (!read("POSITION", 3, d.pos)) r.fail(where, "KHR_draco_mesh_compression has no POSITION attribute");
  for (float f : d.pos)
    if (!std::isfinite(f)) r.fail(where, "Draco POSITION holds NaN or infinity");
  d.has_nor = read("NORMAL", 3, d.nor);
  d.has_uv = read("TEXCOORD_0", 2, d.uv);
  std::vector<std::uint32_t> joints;
  std::vector<float> weights;
  d.has_skin = read("JOINTS_0", 4, joints) && read("WEIGHTS_0", 4, weights);
  if (d.has_skin) d.joints = std::move(joints), d.w = std::move(weights);
  // The JSON's accessors still describe the decoded data: their counts must agree.
  if (attribute(p, "POSITION") >= 0 && r.count(attribute(p, "POSITION"), "POSITION") != d.n)
    r.fail(where, "Draco stream decodes " + std::to_string(d.n) + " points but the POSITION accessor states " +
                      std::to_string(r.count(attribute(p, "POSITION"), "POSITION")));
  d.indexed = true;
  d.idx.reserve(std::size_t(dm->num_faces()) * 3);
  for (draco::FaceIndex f(0); f < dm->num_faces(); ++f)
    for (int k = 0; k < 3; ++k) d.idx.push_back(dm->face(f)[k].value());
  if (dp.indices >= 0 && r.count(dp.indices, "indices") != d.idx.size())
    r.fail(where, "Draco stream decodes " + std::to_string(d.idx.size()) + " indices but the indices accessor states " +
                      std::to_string(r.count(dp.indices, "indices")));
  return d;
}

struct Instance {
  int node, mesh;
  Mat4d world;
};

// Nodes with a mesh reachable from the scene's roots, depth first in child order.
std::vector<Instance> scene_instances(const GltfAsset& asset) {
  std::vector<Instance> out;
  std::vector<int> stack(asset.scene_roots.rbegin(), asset.scene_roots.rend());
  std::set<int> seen;
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    if (!seen.insert(n).second) continue;
    const GltfNode& node = asset.nodes[std::size_t(n)];
    if (node.mesh >= 0) out.push_back({n, node.mesh, asset.world_matrix(n)});
    for (auto it = node.children.rbegin(); it != node.children.rend(); ++it) stack.push_back(*it);
  }
  return out;
}

}  // namespace

void read_mesh_instances(const Reader& r, const DracoPrimitives& draco, GltfAsset& asset) {
  const tinygltf::Model& m = r.model;
  std::vector<Instance> instances = scene_instances(asset);
  if (instances.empty() && !m.meshes.empty()) instances.push_back({-1, 0, Mat4d::Identity()});
  if (instances.empty()) throw InputError(r.file, "", "glTF file has no mesh");
  auto skin_of = [&](const Instance& in) { return in.node >= 0 ? asset.nodes[std::size_t(in.node)].skin : -1; };

  // Attributes present anywhere decide which arrays the merged mesh has.
  bool any_normals = false, any_uvs = false, any_skinned = false;
  for (const Instance& in : instances) {
    any_skinned |= skin_of(in) >= 0;
    for (const tinygltf::Primitive& p : m.meshes[std::size_t(in.mesh)].primitives) {
      any_normals |= attribute(p, "NORMAL") >= 0;
      any_uvs |= attribute(p, "TEXCOORD_0") >= 0;
    }
  }
  // The combined joint table: each skin once, then one rigid entry per unskinned instance.
  std::map<int, std::size_t> skin_offset;
  for (const Instance& in : instances) {
    const int s = skin_of(in);
    if (s < 0 || skin_offset.count(s)) continue;
    skin_offset[s] = asset.skin_joints.joints.size();
    const GltfSkin& sk = asset.skins[std::size_t(s)];
    asset.skin_joints.joints.insert(asset.skin_joints.joints.end(), sk.joints.begin(), sk.joints.end());
    asset.skin_joints.inverse_bind_matrices.insert(asset.skin_joints.inverse_bind_matrices.end(),
                                                   sk.inverse_bind_matrices.begin(), sk.inverse_bind_matrices.end());
    if (asset.skin_joints.name.empty()) asset.skin_joints.name = sk.name, asset.skin_joints.skeleton = sk.skeleton;
  }

  Mesh& mesh = asset.mesh;
  std::vector<std::uint32_t> poly(3);
  detail::PolygonSink sink(asset.stats);
  std::set<int> meshes_seen, skins_seen;
  for (const Instance& in : instances) {
    const int skin = skin_of(in);
    const tinygltf::Mesh& gm = m.meshes[std::size_t(in.mesh)];
    GltfMeshInstance inst;
    inst.node = in.node;
    inst.mesh = in.mesh;
    inst.skin = skin;
    inst.first_vertex = std::uint32_t(mesh.positions.size());
    meshes_seen.insert(in.mesh);
    if (skin >= 0) skins_seen.insert(skin);
    const bool rigid = skin < 0;
    const Eigen::Matrix3d normal_matrix = in.world.topLeftCorner<3, 3>().inverse().transpose();
    std::uint16_t rigid_entry = 0;
    if (rigid && any_skinned) {
      if (asset.skin_joints.joints.size() >= 0xffff) r.fail("node " + std::to_string(in.node), "too many joints");
      rigid_entry = std::uint16_t(asset.skin_joints.joints.size());
      asset.skin_joints.joints.push_back(in.node);
      asset.skin_joints.inverse_bind_matrices.push_back(in.world.inverse());
    }
    for (std::size_t pi = 0; pi < gm.primitives.size(); ++pi) {
      const tinygltf::Primitive& p = gm.primitives[pi];
      const std::string where = "mesh " + std::to_string(in.mesh) + " primitive " + std::to_string(pi);
      const int mode = p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode;
      if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) {
        asset.warnings.push_back(where + ": point or line primitive skipped");
        continue;
      }
      auto dp = draco.find({in.mesh, int(pi)});
      const PrimitiveData d = dp != draco.end() ? draco_data(r, dp->second, p, where) : accessor_data(r, p, where);
      const std::size_t n = d.n, base = mesh.positions.size();
      if (base + n > 0xfffffff0u) r.fail(where, "more than 2^32 vertices");
      GltfPrimitiveRange range;
      range.primitive = int(pi);
      range.material = p.material >= 0 && std::size_t(p.material) < m.materials.size() ? p.material : -1;
      range.first_vertex = std::uint32_t(base);
      range.vertex_count = std::uint32_t(n);
      range.first_triangle = std::uint32_t(mesh.triangles.size());
      range.draco = dp != draco.end();
      for (std::size_t i = 0; i < n; ++i) {
        Vec3d v(d.pos[3 * i], d.pos[3 * i + 1], d.pos[3 * i + 2]);
        if (rigid) v = (in.world * v.homogeneous()).head<3>();
        mesh.positions.push_back(v.cast<float>());
        asset.vertex_source.push_back({in.mesh, int(pi), std::uint32_t(i)});
      }
      if (any_normals) {
        if (d.has_nor) {
          for (std::size_t i = 0; i < n; ++i) {
            Vec3d nv(d.nor[3 * i], d.nor[3 * i + 1], d.nor[3 * i + 2]);
            if (rigid && nv.norm() > 0) nv = (normal_matrix * nv).normalized() * nv.norm();
            mesh.normals.push_back(nv.cast<float>());
          }
        } else {
          mesh.normals.resize(base + n, Vec3f::Zero());
        }
      }
      if (any_uvs) {
        if (d.has_uv) {
          for (std::size_t i = 0; i < n; ++i) mesh.uvs.emplace_back(d.uv[2 * i], d.uv[2 * i + 1]);
        } else {
          mesh.uvs.resize(base + n, Vec2f::Zero());
        }
      }
      if (any_skinned) {
        if (rigid) {
          asset.joints.resize(base + n, {rigid_entry, 0, 0, 0});
          asset.weights.resize(base + n, {1, 0, 0, 0});
        } else if (d.has_skin) {
          const std::size_t offset = skin_offset.at(skin), joint_count = asset.skins[std::size_t(skin)].joints.size();
          for (std::size_t i = 0; i < n; ++i) {
            std::array<std::uint16_t, 4> jj{};
            for (std::size_t k = 0; k < 4; ++k) {
              const std::uint32_t j = d.joints[4 * i + k];
              const float w = d.w[4 * i + k];
              if (j >= joint_count && w != 0.0f)
                r.fail(where, "vertex " + std::to_string(i) + " uses joint " + std::to_string(j) + " but skin " +
                                  std::to_string(skin) + " has " + std::to_string(joint_count));
              const std::size_t mapped = j < joint_count ? offset + j : offset;
              if (mapped > 0xffff) r.fail(where, "joint index above 65535 after combining the skins");
              jj[k] = std::uint16_t(mapped);
            }
            asset.joints.push_back(jj);
            asset.weights.push_back({d.w[4 * i], d.w[4 * i + 1], d.w[4 * i + 2], d.w[4 * i + 3]});
          }
        } else {
          asset.joints.resize(base + n, {0, 0, 0, 0});
          asset.weights.resize(base + n, {0, 0, 0, 0});
        }
      }
      std::vector<std::uint32_t> idx = d.idx;
      if (d.indexed) {
        for (std::size_t i = 0; i < idx.size(); ++i)
          if (idx[i] >= n)
            r.fail(where, "index " + std::to_string(i) + " is " + std::to_string(idx[i]) + " but the primitive has " +
                              std::to_string(n) + " vertices");
      } else {
        idx.resize(n);
        for (std::size_t i = 0; i < n; ++i) idx[i] = std::uint32_t(i);
      }
      const bool named = range.material >= 0 && !m.materials[std::size_t(range.material)].name.empty();
      const std::string label = named ? m.materials[std::size_t(range.material)].name
                                      : (instances.size() == 1 ? "primitive " + std::to_string(pi) : where);
      const std::uint32_t label_index = std::uint32_t(mesh.label_names.size());
      mesh.label_names.push_back(label);
      asset.label_material.push_back(range.material);
      auto add = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
        poly.assign({std::uint32_t(base + a), std::uint32_t(base + b), std::uint32_t(base + c)});
        if (sink.add(mesh.positions, poly, mesh.triangles)) mesh.face_labels.push_back(label_index);
      };
      if (mode == TINYGLTF_MODE_TRIANGLES) {
        if (idx.size() % 3) r.fail(where, std::to_string(idx.size()) + " indices is not a multiple of 3");
        for (std::size_t i = 0; i + 2 < idx.size(); i += 3) add(idx[i], idx[i + 1], idx[i + 2]);
      } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        for (std::size_t i = 0; i + 2 < idx.size(); ++i)
          if (i % 2 == 0) add(idx[i], idx[i + 1], idx[i + 2]);
          else add(idx[i + 1], idx[i], idx[i + 2]);
      } else {
        for (std::size_t i = 1; i + 1 < idx.size(); ++i) add(idx[0], idx[i], idx[i + 1]);
      }
      range.triangle_count = std::uint32_t(mesh.triangles.size()) - range.first_triangle;
      if (mesh.base_color_texture.empty()) {
        mesh.base_color_texture = texture_reference(m, p.material);
        if (mesh.base_color_texture.rfind("embedded:", 0) == 0)
          mesh.base_color_image = embedded_image_bytes(r, base_color_image_index(m, p.material));
      }
      inst.primitives.push_back(range);
      ++asset.primitives_read;
    }
    inst.vertex_count = std::uint32_t(mesh.positions.size()) - inst.first_vertex;
    asset.instances.push_back(std::move(inst));
  }
  sink.finish();
  asset.meshes_read = int(meshes_seen.size());
  asset.skins_read = int(skins_seen.size());
  for (const GltfMeshInstance& inst : asset.instances)
    if (asset.mesh_node < 0 && inst.skin >= 0) asset.mesh_node = inst.node, asset.mesh_index = inst.mesh;
  if (asset.mesh_index < 0) asset.mesh_node = asset.instances.front().node, asset.mesh_index = asset.instances.front().mesh;
  // Every material, with its texture.
  for (std::size_t i = 0; i < m.materials.size(); ++i) {
    GltfMaterial mat;
    mat.name = m.materials[i].name;
    mat.base_color_texture = texture_reference(m, int(i));
    if (mat.base_color_texture.rfind("embedded:", 0) == 0)
      mat.base_color_image = embedded_image_bytes(r, base_color_image_index(m, int(i)));
    asset.materials.push_back(std::move(mat));
  }
  asset.stats.set_identity_vertex_map(mesh.positions.size());
  if (asset.stats.degenerate_faces)
    asset.warnings.push_back(std::to_string(asset.stats.degenerate_faces) + " triangles with a repeated vertex dropped");
}

}  // namespace boneless::detail
