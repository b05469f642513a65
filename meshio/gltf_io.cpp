// glTF 2.0 / GLB reader: container and JSON checks here, parsing by tinygltf, then every
// accessor bounds-checked before its data is copied into GltfAsset (see gltf_io.h).
#include "meshio/gltf_io.h"

#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <nlohmann/json.hpp>

#include "core/byte_reader.h"
#include "core/error.h"
#include "core/text_reader.h"
#include "meshio/triangulate.h"

namespace boneless {

Mat4d GltfNode::local_matrix() const {
  if (has_matrix) return matrix;
  Eigen::Quaterniond q(rotation[3], rotation[0], rotation[1], rotation[2]);
  if (q.norm() > 0) q.normalize();
  Eigen::Affine3d a = Eigen::Translation3d(translation) * q * Eigen::Scaling(scale);
  return a.matrix();
}

Mat4d GltfAsset::world_matrix(int n) const {
  BONELESS_ASSERT(n >= 0 && std::size_t(n) < nodes.size(), "node index out of range");
  Mat4d m = nodes[std::size_t(n)].local_matrix();
  // Parents were checked to form a forest when the file was read.
  for (int p = nodes[std::size_t(n)].parent; p >= 0; p = nodes[std::size_t(p)].parent)
    m = nodes[std::size_t(p)].local_matrix() * m;
  return m;
}

float GltfAnimation::duration() const {
  float d = 0;
  for (const GltfSampler& s : samplers)
    for (float t : s.input) d = std::max(d, t);
  return d;
}

namespace {

constexpr std::uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr std::uint32_t kChunkJson = 0x4E4F534A;
constexpr std::uint32_t kChunkBin = 0x004E4942;

// Images are never decoded here. A data: URI image (no bufferView, no uri kept by tinygltf)
// keeps its encoded bytes in Image::image for embedded_image_bytes(); buffer-view images are
// copied later with our own bounds checks (tinygltf hands the loader an unchecked pointer);
// external files are only referenced by URI.
bool keep_data_uri_image(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                         const unsigned char* bytes, int size, void*) {
  if (image->bufferView < 0 && image->uri.empty() && bytes && size > 0) image->image.assign(bytes, bytes + size);
  return true;
}

int components_of(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    case TINYGLTF_TYPE_MAT2: return 4;
    case TINYGLTF_TYPE_MAT3: return 9;
    case TINYGLTF_TYPE_MAT4: return 16;
    default: return 0;
  }
}

std::size_t component_size(int ctype) {
  switch (ctype) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT: case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_INT: case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    case TINYGLTF_COMPONENT_TYPE_DOUBLE: return 8;
    default: return 0;
  }
}

struct Reader {
  const tinygltf::Model& model;
  std::string file;

  [[noreturn]] void fail(const std::string& where, const std::string& reason) const {
    throw InputError(file, where, reason);
  }

  // Location of accessor `idx`'s elements, all bounds checked. `data` is null for an accessor
  // without a buffer view (all zeros by the spec).
  struct View {
    const unsigned char* data = nullptr;
    std::size_t stride = 0, count = 0;
    int comps = 0, ctype = 0;
    bool normalized = false;
  };

  View view(int idx, const char* use) const {
    const std::string where = "accessor " + std::to_string(idx);
    if (idx < 0 || std::size_t(idx) >= model.accessors.size())
      fail(use, std::string("refers to accessor ") + std::to_string(idx) + " but the file has " +
                    std::to_string(model.accessors.size()));
    const tinygltf::Accessor& a = model.accessors[std::size_t(idx)];
    View v;
    v.comps = components_of(a.type);
    v.ctype = a.componentType;
    v.normalized = a.normalized;
    v.count = a.count;
    const std::size_t csize = component_size(a.componentType);
    if (v.comps == 0 || csize == 0) fail(where, "unknown accessor type or component type");
    if (a.sparse.isSparse) fail(where, "sparse accessors are not supported");
    const std::size_t elem = csize * std::size_t(v.comps);
    if (a.bufferView < 0) {
      if (a.count > (1u << 26)) fail(where, "accessor without data declares " + std::to_string(a.count) + " elements");
      return v;
    }
    if (std::size_t(a.bufferView) >= model.bufferViews.size())
      fail(where, "refers to bufferView " + std::to_string(a.bufferView) + " but the file has " +
                      std::to_string(model.bufferViews.size()));
    const tinygltf::BufferView& bv = model.bufferViews[std::size_t(a.bufferView)];
    if (bv.buffer < 0 || std::size_t(bv.buffer) >= model.buffers.size())
      fail(where, "its bufferView " + std::to_string(a.bufferView) + " refers to a missing buffer");
    const tinygltf::Buffer& buf = model.buffers[std::size_t(bv.buffer)];
    v.stride = bv.byteStride ? bv.byteStride : elem;
    if (v.stride < elem) fail(where, "byteStride " + std::to_string(bv.byteStride) + " is smaller than an element");
    const std::uint64_t need =
        a.count == 0 ? 0 : std::uint64_t(a.byteOffset) + std::uint64_t(v.stride) * (a.count - 1) + elem;
    if (need > bv.byteLength)
      fail(where, std::to_string(a.count) + " elements of " + std::to_string(elem) + " bytes (stride " +
                      std::to_string(v.stride) + ", offset " + std::to_string(a.byteOffset) +
                      ") do not fit in bufferView " + std::to_string(a.bufferView) + " of " +
                      std::to_string(bv.byteLength) + " bytes");
    if (std::uint64_t(bv.byteOffset) + bv.byteLength > buf.data.size())
      fail(where, "bufferView " + std::to_string(a.bufferView) + " (bytes " + std::to_string(bv.byteOffset) + ".." +
                      std::to_string(bv.byteOffset + bv.byteLength) + ") lies outside buffer " +
                      std::to_string(bv.buffer) + " of " + std::to_string(buf.data.size()) + " bytes");
    v.data = buf.data.data() + bv.byteOffset + a.byteOffset;
    return v;
  }

  static double component(const unsigned char* p, int ctype, bool normalized) {
    auto get = [&](auto t) {
      decltype(t) x;
      std::memcpy(&x, p, sizeof x);
      return x;
    };
    switch (ctype) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: return get(float{});
      case TINYGLTF_COMPONENT_TYPE_DOUBLE: return get(double{});
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? get(std::uint8_t{}) / 255.0 : get(std::uint8_t{});
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
        return normalized ? get(std::uint16_t{}) / 65535.0 : get(std::uint16_t{});
      case TINYGLTF_COMPONENT_TYPE_BYTE:
        return normalized ? std::max(get(std::int8_t{}) / 127.0, -1.0) : get(std::int8_t{});
      case TINYGLTF_COMPONENT_TYPE_SHORT:
        return normalized ? std::max(get(std::int16_t{}) / 32767.0, -1.0) : get(std::int16_t{});
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return get(std::uint32_t{});
      case TINYGLTF_COMPONENT_TYPE_INT: return get(std::int32_t{});
    }
    return 0;
  }

  // count x comps floats; throws when the accessor has another number of components.
  std::vector<float> floats(int idx, int comps, const char* use) const {
    View v = view(idx, use);
    if (comps > 0 && v.comps != comps)
      fail("accessor " + std::to_string(idx), std::string(use) + " needs " + std::to_string(comps) +
                                                  " components per element, the accessor has " + std::to_string(v.comps));
    std::vector<float> out(v.count * std::size_t(v.comps), 0.0f);
    if (!v.data) return out;
    const std::size_t cs = component_size(v.ctype);
    for (std::size_t i = 0; i < v.count; ++i)
      for (int k = 0; k < v.comps; ++k)
        out[i * std::size_t(v.comps) + std::size_t(k)] =
            float(component(v.data + i * v.stride + std::size_t(k) * cs, v.ctype, v.normalized));
    for (float f : out)
      if (!std::isfinite(f)) fail("accessor " + std::to_string(idx), std::string(use) + " holds NaN or infinity");
    return out;
  }

  // Unsigned integer elements (indices, joints); float accessors are refused.
  std::vector<std::uint32_t> uints(int idx, int comps, const char* use) const {
    View v = view(idx, use);
    const std::string where = "accessor " + std::to_string(idx);
    if (v.comps != comps)
      fail(where, std::string(use) + " needs " + std::to_string(comps) + " components, the accessor has " +
                      std::to_string(v.comps));
    if (v.ctype != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && v.ctype != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        v.ctype != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      fail(where, std::string(use) + " must be unsigned byte, short or int");
    std::vector<std::uint32_t> out(v.count * std::size_t(comps), 0);
    if (!v.data) return out;
    const std::size_t cs = component_size(v.ctype);
    for (std::size_t i = 0; i < v.count; ++i)
      for (int k = 0; k < comps; ++k)
        out[i * std::size_t(comps) + std::size_t(k)] =
            std::uint32_t(component(v.data + i * v.stride + std::size_t(k) * cs, v.ctype, false));
    return out;
  }

  std::size_t count(int idx, const char* use) const { return view(idx, use).count; }
};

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

void merge_mesh(const Reader& r, GltfAsset& asset) {
  const tinygltf::Model& m = r.model;
  const tinygltf::Mesh& gm = m.meshes[std::size_t(asset.mesh_index)];
  Mesh& mesh = asset.mesh;
  bool any_normals = false, any_uvs = false, any_skin = false;
  for (const tinygltf::Primitive& p : gm.primitives) {
    any_normals |= p.attributes.count("NORMAL") > 0;
    any_uvs |= p.attributes.count("TEXCOORD_0") > 0;
    any_skin |= p.attributes.count("JOINTS_0") > 0 && p.attributes.count("WEIGHTS_0") > 0;
  }
  std::vector<std::uint32_t> poly(3);
  detail::PolygonSink sink(asset.stats);
  for (std::size_t pi = 0; pi < gm.primitives.size(); ++pi) {
    const tinygltf::Primitive& p = gm.primitives[pi];
    const std::string where = "mesh " + std::to_string(asset.mesh_index) + " primitive " + std::to_string(pi);
    const int mode = p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) {
      asset.warnings.push_back(where + ": point or line primitive skipped");
      continue;
    }
    auto attr = [&](const char* name) {
      auto it = p.attributes.find(name);
      return it == p.attributes.end() ? -1 : it->second;
    };
    if (attr("POSITION") < 0) r.fail(where, "primitive has no POSITION attribute");
    const std::vector<float> pos = r.floats(attr("POSITION"), 3, "POSITION");
    const std::size_t n = pos.size() / 3;
    const std::size_t base = mesh.positions.size();
    if (base + n > 0xfffffff0u) r.fail(where, "more than 2^32 vertices");
    auto check_count = [&](const std::vector<float>& v, int comps, const char* name) {
      if (v.size() != n * std::size_t(comps))
        r.fail(where, std::string(name) + " has " + std::to_string(v.size() / std::size_t(comps)) +
                          " elements but POSITION has " + std::to_string(n));
    };
    for (std::size_t i = 0; i < n; ++i) mesh.positions.emplace_back(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]);
    if (any_normals) {
      if (attr("NORMAL") >= 0) {
        const std::vector<float> nor = r.floats(attr("NORMAL"), 3, "NORMAL");
        check_count(nor, 3, "NORMAL");
        for (std::size_t i = 0; i < n; ++i) mesh.normals.emplace_back(nor[3 * i], nor[3 * i + 1], nor[3 * i + 2]);
      } else {
        mesh.normals.resize(base + n, Vec3f::Zero());
      }
    }
    if (any_uvs) {
      if (attr("TEXCOORD_0") >= 0) {
        const std::vector<float> uv = r.floats(attr("TEXCOORD_0"), 2, "TEXCOORD_0");
        check_count(uv, 2, "TEXCOORD_0");
        for (std::size_t i = 0; i < n; ++i) mesh.uvs.emplace_back(uv[2 * i], uv[2 * i + 1]);
      } else {
        mesh.uvs.resize(base + n, Vec2f::Zero());
      }
    }
    if (any_skin) {
      if (attr("JOINTS_0") >= 0 && attr("WEIGHTS_0") >= 0) {
        const std::vector<std::uint32_t> j = r.uints(attr("JOINTS_0"), 4, "JOINTS_0");
        const std::vector<float> w = r.floats(attr("WEIGHTS_0"), 4, "WEIGHTS_0");
        if (j.size() != 4 * n) r.fail(where, "JOINTS_0 count differs from POSITION count");
        check_count(w, 4, "WEIGHTS_0");
        for (std::size_t i = 0; i < n; ++i) {
          std::array<std::uint16_t, 4> jj;
          for (int k = 0; k < 4; ++k) {
            if (j[4 * i + std::size_t(k)] > 0xffff) r.fail(where, "JOINTS_0 value above 65535");
            jj[std::size_t(k)] = std::uint16_t(j[4 * i + std::size_t(k)]);
          }
          asset.joints.push_back(jj);
          asset.weights.push_back({w[4 * i], w[4 * i + 1], w[4 * i + 2], w[4 * i + 3]});
        }
      } else {
        asset.joints.resize(base + n, {0, 0, 0, 0});
        asset.weights.resize(base + n, {0, 0, 0, 0});
      }
    }
    std::vector<std::uint32_t> idx;
    if (p.indices >= 0) {
      idx = r.uints(p.indices, 1, "indices");
      for (std::size_t i = 0; i < idx.size(); ++i)
        if (idx[i] >= n)
          r.fail(where, "index " + std::to_string(i) + " is " + std::to_string(idx[i]) + " but the primitive has " +
                            std::to_string(n) + " vertices");
    } else {
      idx.resize(n);
      for (std::size_t i = 0; i < n; ++i) idx[i] = std::uint32_t(i);
    }
    const std::string label =
        p.material >= 0 && std::size_t(p.material) < m.materials.size() && !m.materials[std::size_t(p.material)].name.empty()
            ? m.materials[std::size_t(p.material)].name
            : "primitive " + std::to_string(pi);
    const std::uint32_t label_index = std::uint32_t(mesh.label_names.size());
    mesh.label_names.push_back(label);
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
    if (mesh.base_color_texture.empty()) {
      mesh.base_color_texture = texture_reference(m, p.material);
      if (mesh.base_color_texture.rfind("embedded:", 0) == 0)
        mesh.base_color_image = embedded_image_bytes(r, base_color_image_index(m, p.material));
    }
  }
  sink.finish();
  asset.stats.set_identity_vertex_map(mesh.positions.size());
  if (asset.stats.degenerate_faces)
    asset.warnings.push_back(std::to_string(asset.stats.degenerate_faces) + " triangles with a repeated vertex dropped");
}

void read_nodes(const Reader& r, GltfAsset& asset) {
  const tinygltf::Model& m = r.model;
  const int count = int(m.nodes.size());
  asset.nodes.resize(m.nodes.size());
  for (int i = 0; i < count; ++i) {
    const tinygltf::Node& gn = m.nodes[std::size_t(i)];
    GltfNode& n = asset.nodes[std::size_t(i)];
    const std::string where = "node " + std::to_string(i);
    n.name = gn.name;
    n.mesh = gn.mesh;
    n.skin = gn.skin;
    if (n.mesh >= int(m.meshes.size())) r.fail(where, "refers to mesh " + std::to_string(n.mesh) + " which does not exist");
    if (n.skin >= int(m.skins.size())) r.fail(where, "refers to skin " + std::to_string(n.skin) + " which does not exist");
    if (gn.matrix.size() == 16) {
      n.has_matrix = true;
      for (int k = 0; k < 16; ++k) n.matrix(k % 4, k / 4) = gn.matrix[std::size_t(k)];
    } else if (!gn.matrix.empty()) {
      r.fail(where, "matrix has " + std::to_string(gn.matrix.size()) + " numbers, not 16");
    }
    if (gn.translation.size() == 3) n.translation = Vec3d(gn.translation[0], gn.translation[1], gn.translation[2]);
    else if (!gn.translation.empty()) r.fail(where, "translation does not have 3 numbers");
    if (gn.rotation.size() == 4)
      n.rotation = Eigen::Vector4d(gn.rotation[0], gn.rotation[1], gn.rotation[2], gn.rotation[3]);
    else if (!gn.rotation.empty()) r.fail(where, "rotation does not have 4 numbers");
    if (gn.scale.size() == 3) n.scale = Vec3d(gn.scale[0], gn.scale[1], gn.scale[2]);
    else if (!gn.scale.empty()) r.fail(where, "scale does not have 3 numbers");
    for (int c : gn.children) {
      if (c < 0 || c >= count) r.fail(where, "child " + std::to_string(c) + " does not exist");
      if (asset.nodes[std::size_t(c)].parent >= 0 || c == i)
        r.fail(where, "node " + std::to_string(c) + " has more than one parent");
      asset.nodes[std::size_t(c)].parent = i;
      n.children.push_back(c);
    }
  }
  // A forest has no cycles: walking up from any node must reach a root within `count` steps.
  for (int i = 0; i < count; ++i) {
    int steps = 0;
    for (int p = asset.nodes[std::size_t(i)].parent; p >= 0; p = asset.nodes[std::size_t(p)].parent)
      if (++steps > count) r.fail("node " + std::to_string(i), "node hierarchy has a cycle");
  }
  const int scene = m.defaultScene >= 0 ? m.defaultScene : (m.scenes.empty() ? -1 : 0);
  if (scene >= 0 && std::size_t(scene) < m.scenes.size()) {
    for (int n : m.scenes[std::size_t(scene)].nodes) {
      if (n < 0 || n >= count) r.fail("scene " + std::to_string(scene), "refers to node " + std::to_string(n) + " which does not exist");
      asset.scene_roots.push_back(n);
    }
  } else {
    for (int i = 0; i < count; ++i)
      if (asset.nodes[std::size_t(i)].parent < 0) asset.scene_roots.push_back(i);
  }
}

void read_skins(const Reader& r, GltfAsset& asset) {
  const tinygltf::Model& m = r.model;
  for (std::size_t s = 0; s < m.skins.size(); ++s) {
    const tinygltf::Skin& gs = m.skins[s];
    const std::string where = "skin " + std::to_string(s);
    GltfSkin skin;
    skin.name = gs.name;
    skin.skeleton = gs.skeleton;
    if (skin.skeleton >= int(m.nodes.size())) r.fail(where, "skeleton node does not exist");
    for (int j : gs.joints) {
      if (j < 0 || j >= int(m.nodes.size())) r.fail(where, "joint node " + std::to_string(j) + " does not exist");
      skin.joints.push_back(j);
    }
    if (gs.inverseBindMatrices >= 0) {
      const std::vector<float> ibm = r.floats(gs.inverseBindMatrices, 16, "inverseBindMatrices");
      if (ibm.size() / 16 < skin.joints.size())
        r.fail(where, "has " + std::to_string(skin.joints.size()) + " joints but " + std::to_string(ibm.size() / 16) +
                          " inverse bind matrices");
      for (std::size_t j = 0; j < skin.joints.size(); ++j) {
        Mat4d mat;
        for (int k = 0; k < 16; ++k) mat(k % 4, k / 4) = ibm[16 * j + std::size_t(k)];
        skin.inverse_bind_matrices.push_back(mat);
      }
    } else {
      skin.inverse_bind_matrices.assign(skin.joints.size(), Mat4d::Identity());
    }
    asset.skins.push_back(std::move(skin));
  }
  for (std::size_t v = 0; v < asset.joints.size(); ++v) {
    const int skin = asset.mesh_node >= 0 ? asset.nodes[std::size_t(asset.mesh_node)].skin : -1;
    if (skin < 0) break;
    for (int k = 0; k < 4; ++k)
      if (asset.joints[v][std::size_t(k)] >= asset.skins[std::size_t(skin)].joints.size() &&
          asset.weights[v][std::size_t(k)] != 0.0f)
        r.fail("mesh " + std::to_string(asset.mesh_index), "vertex " + std::to_string(v) + " uses joint " +
                                                                std::to_string(asset.joints[v][std::size_t(k)]) +
                                                                " but the skin has " +
                                                                std::to_string(asset.skins[std::size_t(skin)].joints.size()));
  }
}

void read_animations(const Reader& r, GltfAsset& asset) {
  const tinygltf::Model& m = r.model;
  for (std::size_t a = 0; a < m.animations.size(); ++a) {
    const tinygltf::Animation& ga = m.animations[a];
    const std::string where = "animation " + std::to_string(a);
    GltfAnimation anim;
    anim.name = ga.name;
    for (const tinygltf::AnimationSampler& gs : ga.samplers) {
      GltfSampler s;
      if (gs.interpolation.empty() || gs.interpolation == "LINEAR") s.interpolation = GltfInterpolation::kLinear;
      else if (gs.interpolation == "STEP") s.interpolation = GltfInterpolation::kStep;
      else if (gs.interpolation == "CUBICSPLINE") s.interpolation = GltfInterpolation::kCubicSpline;
      else r.fail(where, "interpolation '" + gs.interpolation + "' unknown");
      s.input = r.floats(gs.input, 1, "animation sampler input");
      for (std::size_t i = 1; i < s.input.size(); ++i)
        if (s.input[i] < s.input[i - 1]) r.fail(where, "key times decrease at key " + std::to_string(i));
      s.output = r.floats(gs.output, -1, "animation sampler output");
      s.components = r.view(gs.output, "animation sampler output").comps;
      anim.samplers.push_back(std::move(s));
    }
    for (const tinygltf::AnimationChannel& gc : ga.channels) {
      GltfChannel c;
      c.sampler = gc.sampler;
      c.node = gc.target_node;
      if (c.sampler < 0 || std::size_t(c.sampler) >= anim.samplers.size()) r.fail(where, "channel refers to a missing sampler");
      if (c.node >= int(m.nodes.size())) r.fail(where, "channel targets node " + std::to_string(c.node) + " which does not exist");
      if (gc.target_path == "translation") c.path = GltfPath::kTranslation;
      else if (gc.target_path == "rotation") c.path = GltfPath::kRotation;
      else if (gc.target_path == "scale") c.path = GltfPath::kScale;
      else if (gc.target_path == "weights") c.path = GltfPath::kWeights;
      else r.fail(where, "channel path '" + gc.target_path + "' unknown");
      GltfSampler& s = anim.samplers[std::size_t(c.sampler)];
      const int want = c.path == GltfPath::kRotation ? 4 : c.path == GltfPath::kWeights ? 0 : 3;
      if (want && s.components != want)
        r.fail(where, "channel " + gc.target_path + " needs " + std::to_string(want) + " components per key");
      if (c.path == GltfPath::kWeights && s.components == 1 && !s.input.empty())
        s.components = int(s.output.size() / s.input.size() / (s.interpolation == GltfInterpolation::kCubicSpline ? 3 : 1));
      const std::size_t per_key = std::size_t(std::max(s.components, 1)) *
                                  (s.interpolation == GltfInterpolation::kCubicSpline ? 3 : 1);
      if (s.output.size() != s.input.size() * per_key)
        r.fail(where, "sampler " + std::to_string(c.sampler) + " has " + std::to_string(s.input.size()) + " keys but " +
                          std::to_string(s.output.size()) + " output numbers");
      anim.channels.push_back(c);
    }
    asset.animations.push_back(std::move(anim));
  }
}

// Checks the GLB container; returns the JSON chunk's offset and length.
std::pair<std::size_t, std::size_t> check_glb(std::string_view bytes, const std::string& file) {
  detail::ByteCursor b(bytes, file, 0, true);
  if (bytes.size() < 12) b.fail_truncated("the 12-byte GLB header");
  if (b.read_unchecked<std::uint32_t>() != kGlbMagic) b.fail_at(0, "not a GLB file (magic is not 'glTF')");
  const std::uint32_t version = b.read_unchecked<std::uint32_t>();
  if (version != 2) b.fail_at(4, "GLB version " + std::to_string(version) + " is not supported (only 2)");
  const std::uint32_t length = b.read_unchecked<std::uint32_t>();
  if (length != bytes.size())
    b.fail_at(8, "GLB header declares " + std::to_string(length) + " bytes but the file has " +
                     std::to_string(bytes.size()));
  if (b.remaining() < 8) b.fail_truncated("the JSON chunk header");
  const std::uint32_t json_len = b.read_unchecked<std::uint32_t>();
  const std::uint32_t json_type = b.read_unchecked<std::uint32_t>();
  if (json_type != kChunkJson) b.fail_at(16, "first GLB chunk is not JSON");
  if (json_len > b.remaining())
    b.fail_at(12, "JSON chunk declares " + std::to_string(json_len) + " bytes but only " +
                      std::to_string(b.remaining()) + " follow");
  const std::size_t json_at = b.offset();
  b.skip(json_len, "the JSON chunk");
  while (b.remaining() > 0) {
    const std::size_t at = b.offset();
    if (b.remaining() < 8) b.fail_truncated("a chunk header");
    const std::uint32_t len = b.read_unchecked<std::uint32_t>();
    const std::uint32_t type = b.read_unchecked<std::uint32_t>();
    if (len > b.remaining())
      b.fail_at(at, "chunk declares " + std::to_string(len) + " bytes but only " + std::to_string(b.remaining()) +
                        " follow");
    (void)type;  // BIN or an unknown chunk (ignored by the spec)
    b.skip(len, "a chunk");
  }
  return {json_at, json_len};
}

// JSON syntax check with a precise location; tinygltf's own messages lack one.
void check_json(std::string_view json, const std::string& file, std::size_t base, bool binary) {
  try {
    nlohmann::json doc = nlohmann::json::parse(json.begin(), json.end());
    (void)doc;
  } catch (const nlohmann::json::exception& e) {
    // parse_error knows its byte; other errors (number overflow) are located at the start.
    const auto* pe = dynamic_cast<const nlohmann::json::parse_error*>(&e);
    const std::size_t at = pe && pe->byte > 0 ? std::size_t(pe->byte) - 1 : 0;
    std::string reason = e.what();
    if (binary) throw InputError(file, at_byte(base + at), "invalid JSON: " + reason);
    const std::int64_t line = 1 + std::count(json.begin(), json.begin() + std::ptrdiff_t(std::min(at, json.size())), '\n');
    throw InputError(file, at_line(line), "invalid JSON: " + reason);
  }
}

}  // namespace

GltfAsset read_gltf(const std::filesystem::path& path) {
  const std::string bytes = detail::read_whole_file(path);
  std::error_code ec;
  std::filesystem::path folder = std::filesystem::absolute(path, ec).parent_path();
  const bool glb_name = detail::to_lower(path.extension().string()) == ".glb";
  return parse_gltf(bytes, path.string(), folder, glb_name);
}

GltfAsset parse_gltf(std::string_view bytes, const std::string& file, const std::filesystem::path& folder,
                     bool expect_glb) {
  const bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  std::string where_json;
  if (binary) {
    auto [at, len] = check_glb(bytes, file);
    check_json(bytes.substr(at, len), file, at, true);
    where_json = "JSON chunk at " + at_byte(at);
  } else {
    if (expect_glb) throw InputError(file, at_byte(0), "not a GLB file (magic is not 'glTF')");
    check_json(bytes, file, 0, false);
    where_json = "JSON";
  }
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&keep_data_uri_image, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  bool ok = false;
  if (bytes.size() > 0xffffffffull) throw InputError(file, "", "file larger than 4 GiB");
  try {
    if (binary)
      ok = loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                       unsigned(bytes.size()), folder.string());
    else
      ok = loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(), unsigned(bytes.size()), folder.string());
  } catch (const std::exception& e) {
    throw InputError(file, where_json, std::string("glTF could not be loaded: ") + e.what());
  }
  auto one_line = [](std::string s) {
    for (char& c : s)
      if (c == '\n' || c == '\r') c = ' ';
    while (!s.empty() && s.back() == ' ') s.pop_back();
    return s;
  };
  if (!ok)
    throw InputError(file, where_json, "glTF could not be loaded: " + one_line(err.empty() ? warn : err));

  for (const std::string& ext : model.extensionsRequired)
    if (ext != "KHR_materials_unlit" && ext != "KHR_texture_transform" && ext != "KHR_mesh_quantization")
      throw InputError(file, where_json, "glTF requires extension '" + ext + "', which is not supported");
  GltfAsset asset;
  if (!warn.empty()) asset.warnings.push_back(one_line(warn));
  if (!err.empty()) asset.warnings.push_back(one_line(err));
  Reader r{model, file};
  read_nodes(r, asset);
  // The mesh: the one on the first skinned node, else on the first node with a mesh, else mesh 0.
  for (int pass = 0; pass < 2 && asset.mesh_node < 0; ++pass)
    for (std::size_t i = 0; i < asset.nodes.size(); ++i)
      if (asset.nodes[i].mesh >= 0 && (pass == 1 || asset.nodes[i].skin >= 0)) {
        asset.mesh_node = int(i);
        break;
      }
  asset.mesh_index = asset.mesh_node >= 0 ? asset.nodes[std::size_t(asset.mesh_node)].mesh : (model.meshes.empty() ? -1 : 0);
  if (asset.mesh_index < 0) throw InputError(file, where_json, "glTF file has no mesh");
  merge_mesh(r, asset);
  read_skins(r, asset);
  read_animations(r, asset);
  asset.stats.warnings = asset.warnings;
  validate_mesh(asset.mesh, file);
  return asset;
}

}  // namespace boneless
