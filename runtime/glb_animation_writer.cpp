// glTF 2.0 binary (.glb) writer for an animated mesh as morph targets (glTF 2.0 specification,
// 3.7.2.2 "Morph Targets" and 3.11 "Animations"): the rest mesh is the base (POSITION, NORMAL,
// TEXCOORD_0, uint32 indices, a material with the base-colour texture), each key frame is one
// morph target (POSITION and NORMAL displacements from the base), and one animation drives the
// mesh's weights: at key k's time the weights are one-hot on target k, so STEP shows key frames
// exactly and LINEAR blends neighbouring keys (at key times the pose is exact either way).
// Displacements stream to a temporary file as frames arrive; close() writes the JSON, which needs
// every accessor's min/max, then the binary chunk: the static part, then the displacements.
#include <algorithm>
#include <bit>
#include <cstring>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/error.h"
#include "runtime/internal/animation_writer_internal.h"
#include "runtime/internal/staged_file.h"

namespace boneless::runtime::detail {
namespace {

using nlohmann::json;

void put_le32(std::string& s, std::uint32_t u) {
  for (int i = 0; i < 4; ++i) s += char((u >> (8 * i)) & 0xff);
}
void put_float(std::string& s, float f) { put_le32(s, std::bit_cast<std::uint32_t>(f)); }
void pad4(std::string& s, char with = '\0') {
  while (s.size() % 4) s += with;
}

json vec_json(const Vec3f& v) { return json::array({v.x(), v.y(), v.z()}); }

std::string mime_of(const std::vector<std::uint8_t>& b) {
  if (b.size() >= 3 && b[0] == 0xff && b[1] == 0xd8 && b[2] == 0xff) return "image/jpeg";
  return "image/png";
}

class GlbWriter final : public AnimationWriter {
 public:
  GlbWriter(const std::filesystem::path& path, const Mesh& rest, const AnimationOptions& o)
      : out_(path), deltas_(path, "targets"), rest_(rest), frames_(o.frame_count), fps_(o.fps), step_(o.step),
        keys_(glb_key_frames(o.frame_count, o.keys)), normals_(rest) {
    base_normals_ = rest.has_normals() ? rest.normals : normals_.compute(rest.positions);
    buffer_.reserve(rest.vertex_count() * 24);
  }

  void write_frame(std::span<const Vec3f> p) override {
    if (p.size() != rest_.vertex_count()) throw std::invalid_argument("glTF writer: wrong number of points");
    if (written_ == frames_) throw std::invalid_argument("glTF writer: more frames than announced");
    const std::size_t k = targets_written_;
    if (k < keys_.size() && keys_[k] == written_) {
      const std::vector<Vec3f>& n = normals_.compute(p);
      BoundingBox pbox, nbox;
      buffer_.clear();
      // POSITION displacements of all vertices, then NORMAL displacements.
      for (std::size_t i = 0; i < p.size(); ++i) {
        const Vec3f d = p[i] - rest_.positions[i];
        pbox.min = pbox.min.cwiseMin(d);
        pbox.max = pbox.max.cwiseMax(d);
        put_float(buffer_, d.x());
        put_float(buffer_, d.y());
        put_float(buffer_, d.z());
      }
      for (std::size_t i = 0; i < p.size(); ++i) {
        const Vec3f d = n[i] - base_normals_[i];
        nbox.min = nbox.min.cwiseMin(d);
        nbox.max = nbox.max.cwiseMax(d);
        put_float(buffer_, d.x());
        put_float(buffer_, d.y());
        put_float(buffer_, d.z());
      }
      deltas_.write(buffer_);
      position_boxes_.push_back(pbox);
      normal_boxes_.push_back(nbox);
      ++targets_written_;
    }
    ++written_;
  }

  void close() override {
    if (written_ != frames_)
      throw InputError(out_.target().string(), "", "glTF: " + std::to_string(written_) + " frames written of the " +
                                                       std::to_string(frames_) + " announced");
    const std::size_t n = rest_.vertex_count(), K = keys_.size();
    std::string bin;  // the static part of the binary chunk
    json views = json::array(), accessors = json::array();
    auto add_view = [&](std::size_t offset, std::size_t length, int target) {
      json v = {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", length}};
      if (target) v["target"] = target;
      views.push_back(v);
      return int(views.size()) - 1;
    };
    auto add_accessor = [&](int view, std::size_t offset, std::size_t count, int ctype, const char* type) {
      json a = {{"bufferView", view}, {"componentType", ctype}, {"count", count}, {"type", type}};
      if (offset) a["byteOffset"] = offset;
      accessors.push_back(a);
      return int(accessors.size()) - 1;
    };
    constexpr int kFloat = 5126, kUint = 5125, kArray = 34962, kElements = 34963;
    // Indices.
    std::size_t at = bin.size();
    for (const Tri& t : rest_.triangles)
      for (int c = 0; c < 3; ++c) put_le32(bin, t[c]);
    const int indices = add_accessor(add_view(at, bin.size() - at, kElements), 0, rest_.triangle_count() * 3, kUint, "SCALAR");
    // Positions with their bounds.
    at = bin.size();
    for (const Vec3f& v : rest_.positions) put_float(bin, v.x()), put_float(bin, v.y()), put_float(bin, v.z());
    const int position = add_accessor(add_view(at, bin.size() - at, kArray), 0, n, kFloat, "VEC3");
    const BoundingBox box = bounding_box(rest_.positions);
    accessors[std::size_t(position)]["min"] = vec_json(box.min);
    accessors[std::size_t(position)]["max"] = vec_json(box.max);
    at = bin.size();
    for (const Vec3f& v : base_normals_) put_float(bin, v.x()), put_float(bin, v.y()), put_float(bin, v.z());
    const int normal = add_accessor(add_view(at, bin.size() - at, kArray), 0, n, kFloat, "VEC3");
    int uv = -1;
    if (rest_.has_uvs()) {
      at = bin.size();
      for (const Vec2f& t : rest_.uvs) put_float(bin, t.x()), put_float(bin, t.y());
      uv = add_accessor(add_view(at, bin.size() - at, kArray), 0, n, kFloat, "VEC2");
    }
    int image_view = -1;
    if (!rest_.base_color_image.empty()) {
      at = bin.size();
      bin.append(reinterpret_cast<const char*>(rest_.base_color_image.data()), rest_.base_color_image.size());
      image_view = add_view(at, bin.size() - at, 0);
      pad4(bin);
    }
    // Animation: key times and one-hot weights.
    at = bin.size();
    for (std::size_t k = 0; k < K; ++k) put_float(bin, float(double(keys_[k]) / fps_));
    const int times = add_accessor(add_view(at, bin.size() - at, 0), 0, K, kFloat, "SCALAR");
    accessors[std::size_t(times)]["min"] = json::array({float(double(keys_.front()) / fps_)});
    accessors[std::size_t(times)]["max"] = json::array({float(double(keys_.back()) / fps_)});
    at = bin.size();
    for (std::size_t k = 0; k < K; ++k)
      for (std::size_t j = 0; j < K; ++j) put_float(bin, j == k ? 1.0f : 0.0f);
    const int weights = add_accessor(add_view(at, bin.size() - at, 0), 0, K * K, kFloat, "SCALAR");
    // Morph targets: one view over the streamed displacements, two accessors per target.
    const std::size_t target_bytes = n * 24;
    const int target_view = add_view(bin.size(), target_bytes * K, kArray);
    json targets = json::array(), names = json::array();
    for (std::size_t k = 0; k < K; ++k) {
      const int tp = add_accessor(target_view, k * target_bytes, n, kFloat, "VEC3");
      accessors[std::size_t(tp)]["min"] = vec_json(position_boxes_[k].min);
      accessors[std::size_t(tp)]["max"] = vec_json(position_boxes_[k].max);
      const int tn = add_accessor(target_view, k * target_bytes + n * 12, n, kFloat, "VEC3");
      targets.push_back({{"POSITION", tp}, {"NORMAL", tn}});
      names.push_back("frame " + std::to_string(keys_[k]));
    }
    json attributes = {{"POSITION", position}, {"NORMAL", normal}};
    if (uv >= 0) attributes["TEXCOORD_0"] = uv;
    json primitive = {{"attributes", attributes}, {"indices", indices}, {"mode", 4}, {"targets", targets}, {"material", 0}};
    json material = {{"name", "material"}, {"pbrMetallicRoughness", {{"metallicFactor", 0.0}, {"roughnessFactor", 0.8}}}};
    json doc = {{"asset", {{"version", "2.0"}, {"generator", "boneless export"}}}};
    const bool texture_file = rest_.base_color_image.empty() && !rest_.base_color_texture.empty() &&
                              rest_.base_color_texture.rfind("embedded:", 0) != 0;
    if ((image_view >= 0 || texture_file) && uv >= 0) {
      json image = image_view >= 0 ? json{{"bufferView", image_view}, {"mimeType", mime_of(rest_.base_color_image)}}
                                   : json{{"uri", rest_.base_color_texture}};
      doc["images"] = json::array({image});
      doc["samplers"] = json::array({{{"magFilter", 9729}, {"minFilter", 9987}}});
      doc["textures"] = json::array({{{"source", 0}, {"sampler", 0}}});
      material["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
    }
    doc["materials"] = json::array({material});
    doc["meshes"] = json::array(
        {{{"name", "Mesh"}, {"primitives", json::array({primitive})}, {"weights", std::vector<float>(K, 0.0f)},
          {"extras", {{"targetNames", names}}}}});
    doc["nodes"] = json::array({{{"name", "Anim"}, {"mesh", 0}}});
    doc["scenes"] = json::array({{{"nodes", json::array({0})}}});
    doc["scene"] = 0;
    doc["animations"] = json::array(
        {{{"name", "boneless"},
          {"channels", json::array({{{"sampler", 0}, {"target", {{"node", 0}, {"path", "weights"}}}}})},
          {"samplers", json::array({{{"input", times}, {"output", weights},
                                     {"interpolation", step_ ? "STEP" : "LINEAR"}}})}}});
    doc["bufferViews"] = views;
    doc["accessors"] = accessors;
    const std::uint64_t bin_length = bin.size() + target_bytes * K;
    if (bin_length > 0xfffffff0ull) throw InputError(out_.target().string(), "", "the animation needs more than 4 GiB; pass --keys N");
    doc["buffers"] = json::array({{{"byteLength", bin_length}}});
    std::string text = doc.dump();
    pad4(text, ' ');
    const std::uint64_t total = 12 + 8 + text.size() + 8 + bin_length;
    if (total > 0xffffffffull) throw InputError(out_.target().string(), "", "the animation needs more than 4 GiB; pass --keys N");
    std::string head;
    put_le32(head, 0x46546C67);  // "glTF"
    put_le32(head, 2);
    put_le32(head, std::uint32_t(total));
    put_le32(head, std::uint32_t(text.size()));
    put_le32(head, 0x4E4F534A);  // JSON
    head += text;
    put_le32(head, std::uint32_t(bin_length));
    put_le32(head, 0x004E4942);  // BIN
    head += bin;
    out_.write(head);
    out_.append(deltas_);
    out_.commit();
  }

 private:
  StagedFile out_, deltas_;
  const Mesh& rest_;
  std::size_t frames_;
  double fps_;
  bool step_;
  std::vector<std::size_t> keys_;
  FrameNormals normals_;
  std::vector<Vec3f> base_normals_;
  std::vector<BoundingBox> position_boxes_, normal_boxes_;
  std::size_t written_ = 0, targets_written_ = 0;
  std::string buffer_;
};

}  // namespace

std::unique_ptr<AnimationWriter> make_glb_writer(const std::filesystem::path& path, const Mesh& rest,
                                                 const AnimationOptions& options) {
  return std::make_unique<GlbWriter>(path, rest, options);
}

}  // namespace boneless::runtime::detail
