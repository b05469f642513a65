// The bounds-checked accessor reader the glTF reader's files share (gltf_io.cpp: container,
// nodes, skins, animations; gltf_mesh.cpp: the mesh instances, Draco). Internal to meshio/.
#pragma once

#include <tiny_gltf.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "meshio/gltf_io.h"

namespace boneless::detail {

inline int components_of(int type) {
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

inline std::size_t component_size(int ctype) {
  switch (ctype) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT: case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_INT: case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    case TINYGLTF_COMPONENT_TYPE_DOUBLE: return 8;
    default: return 0;
  }
}

// A primitive compressed with KHR_draco_mesh_compression, as the JSON states it. Its "indices"
// are removed from the JSON before tinygltf sees it (tinygltf refuses an indices accessor
// without a bufferView); the decoder fills them.
struct DracoPrimitive {
  int buffer_view = -1;
  std::map<std::string, int> attributes;  // glTF attribute name -> Draco attribute unique id
  int indices = -1;                       // the indices accessor the JSON gave (for its count)
};
using DracoPrimitives = std::map<std::pair<int, int>, DracoPrimitive>;  // (mesh, primitive)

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

// Reads every mesh instance of the default scene into asset (gltf_mesh.cpp). Needs asset.nodes
// and asset.scene_roots (read_nodes) and asset.skins (read_skins) read first.
void read_mesh_instances(const Reader& r, const DracoPrimitives& draco, GltfAsset& asset);

}  // namespace boneless::detail
