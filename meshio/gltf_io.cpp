// glTF 2.0 / GLB reader: container and JSON checks here, parsing by tinygltf, then every
// accessor bounds-checked before its data is copied into GltfAsset (see gltf_io.h).
#include "meshio/gltf_io.h"

#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <tuple>
#include <nlohmann/json.hpp>

#include "core/byte_reader.h"
#include "core/error.h"
#include "core/text_reader.h"
#include "meshio/gltf_reader_internal.h"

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

void read_nodes(const detail::Reader& r, GltfAsset& asset) {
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

void read_skins(const detail::Reader& r, GltfAsset& asset) {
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
}

void read_animations(const detail::Reader& r, GltfAsset& asset) {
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

// The extensions this reader handles when a file requires them.
bool supported_required_extension(const std::string& ext) {
  return ext == "KHR_materials_unlit" || ext == "KHR_texture_transform" || ext == "KHR_mesh_quantization" ||
         ext == "KHR_draco_mesh_compression";
}

// Checks extensionsRequired (refusing what is not supported, by name) and collects the Draco
// primitives. Returns the JSON tinygltf should parse instead, or "" when the original will do.
std::string prepare_json(std::string_view json, const std::string& file, const std::string& where,
                         detail::DracoPrimitives& draco) {
  nlohmann::json doc = nlohmann::json::parse(json.begin(), json.end(), nullptr, false);
  if (!doc.is_object()) return {};  // tinygltf reports what is wrong with it
  if (auto req = doc.find("extensionsRequired"); req != doc.end() && req->is_array())
    for (const auto& e : *req)
      if (e.is_string() && !supported_required_extension(e.get<std::string>()))
        throw InputError(file, where, "glTF requires extension '" + e.get<std::string>() + "', which is not supported");
  bool changed = false;
  auto meshes = doc.find("meshes");
  if (meshes == doc.end() || !meshes->is_array()) return {};
  for (std::size_t mi = 0; mi < meshes->size(); ++mi) {
    auto& mesh = (*meshes)[mi];
    if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
    for (std::size_t pi = 0; pi < mesh["primitives"].size(); ++pi) {
      auto& p = mesh["primitives"][pi];
      if (!p.is_object() || !p.contains("extensions") || !p["extensions"].is_object()) continue;
      auto ext = p["extensions"].find("KHR_draco_mesh_compression");
      if (ext == p["extensions"].end()) continue;
      const std::string at = "mesh " + std::to_string(mi) + " primitive " + std::to_string(pi);
      if (!ext->is_object() || !ext->contains("bufferView") || !(*ext)["bufferView"].is_number_integer() ||
          !ext->contains("attributes") || !(*ext)["attributes"].is_object())
        throw InputError(file, at, "KHR_draco_mesh_compression needs an integer bufferView and an attributes object");
      detail::DracoPrimitive d;
      d.buffer_view = (*ext)["bufferView"].get<int>();
      for (auto it = (*ext)["attributes"].begin(); it != (*ext)["attributes"].end(); ++it) {
        if (!it.value().is_number_integer() || it.value().get<long long>() < 0 || it.value().get<long long>() > 0xffffff)
          throw InputError(file, at, "KHR_draco_mesh_compression attribute " + it.key() + " is not a valid id");
        d.attributes[it.key()] = it.value().get<int>();
      }
      if (p.contains("indices") && p["indices"].is_number_integer()) d.indices = p["indices"].get<int>();
      p.erase("indices");
      draco[{int(mi), int(pi)}] = d;
      changed = true;
    }
  }
  return changed ? doc.dump() : std::string();
}

// The GLB with its JSON chunk replaced (padded with spaces), the other chunks as they were.
std::string rebuild_glb(std::string_view bytes, std::size_t json_at, std::size_t json_len, std::string json) {
  while (json.size() % 4) json += ' ';
  std::string out(bytes.substr(0, 12));
  auto put = [&](std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out += char((v >> (8 * i)) & 0xff);
  };
  put(std::uint32_t(json.size()));
  put(kChunkJson);
  out += json;
  out.append(bytes.substr(json_at + json_len));
  const std::uint32_t total = std::uint32_t(out.size());
  for (int i = 0; i < 4; ++i) out[std::size_t(8 + i)] = char((total >> (8 * i)) & 0xff);
  return out;
}

}  // namespace

int GltfAsset::instance_of(std::uint32_t v) const {
  for (std::size_t i = 0; i < instances.size(); ++i)
    if (v >= instances[i].first_vertex && v - instances[i].first_vertex < instances[i].vertex_count) return int(i);
  return -1;
}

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
  std::size_t json_at = 0, json_len = bytes.size();
  if (binary) {
    std::tie(json_at, json_len) = check_glb(bytes, file);
    check_json(bytes.substr(json_at, json_len), file, json_at, true);
    where_json = "JSON chunk at " + at_byte(json_at);
  } else {
    if (expect_glb) throw InputError(file, at_byte(0), "not a GLB file (magic is not 'glTF')");
    check_json(bytes, file, 0, false);
    where_json = "JSON";
  }
  // Extensions are checked before tinygltf sees the file (it fails on some with messages that
  // do not name them); Draco primitives lose their "indices" for it (see DracoPrimitive).
  detail::DracoPrimitives draco;
  const std::string patched_json = prepare_json(bytes.substr(json_at, json_len), file, where_json, draco);
  std::string patched;
  if (!patched_json.empty()) patched = binary ? rebuild_glb(bytes, json_at, json_len, patched_json) : patched_json;
  const std::string_view input = patched.empty() ? bytes : std::string_view(patched);
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&keep_data_uri_image, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  bool ok = false;
  if (input.size() > 0xffffffffull) throw InputError(file, "", "file larger than 4 GiB");
  try {
    if (binary)
      ok = loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(input.data()),
                                       unsigned(input.size()), folder.string());
    else
      ok = loader.LoadASCIIFromString(&model, &err, &warn, input.data(), unsigned(input.size()), folder.string());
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

  GltfAsset asset;
  if (!warn.empty()) asset.warnings.push_back(one_line(warn));
  if (!err.empty()) asset.warnings.push_back(one_line(err));
  detail::Reader r{model, file};
  read_nodes(r, asset);
  read_skins(r, asset);
  detail::read_mesh_instances(r, draco, asset);
  read_animations(r, asset);
  asset.stats.warnings = asset.warnings;
  validate_mesh(asset.mesh, file);
  return asset;
}

}  // namespace boneless
