// Animated-mesh writers: the format chosen by extension, PC2 through Pc2Writer, MDD here
// (see animation_writer.h for the layouts), USD and glTF in their own files.
#include "runtime/animation_writer.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cstring>
#include <stdexcept>

#include "core/error.h"
#include "runtime/internal/animation_writer_internal.h"
#include "runtime/point_cache.h"
#include "runtime/internal/staged_file.h"

namespace boneless::runtime {

AnimationFormat animation_format_of(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".pc2") return AnimationFormat::kPc2;
  if (ext == ".mdd") return AnimationFormat::kMdd;
  if (ext == ".usda") return AnimationFormat::kUsda;
  if (ext == ".glb") return AnimationFormat::kGlb;
  throw InputError(path.string(), "", "unknown animation format '" + ext + "' (expected .pc2, .mdd, .usda or .glb)");
}

std::vector<std::size_t> glb_key_frames(std::size_t frame_count, std::size_t keys) {
  std::vector<std::size_t> out;
  if (frame_count == 0) return out;
  if (keys == 0 || keys >= frame_count) {
    out.resize(frame_count);
    for (std::size_t i = 0; i < frame_count; ++i) out[i] = i;
    return out;
  }
  if (keys == 1) return {0};
  for (std::size_t k = 0; k < keys; ++k)
    out.push_back((k * (frame_count - 1) + (keys - 1) / 2) / (keys - 1));
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

namespace detail {

FrameNormals::FrameNormals(const Mesh& rest) : welded_(weld(rest)) {
  welded_positions_.resize(welded_.positions.size());
  out_.resize(rest.vertex_count());
}

const std::vector<Vec3f>& FrameNormals::compute(std::span<const Vec3f> positions) {
  for (std::size_t k = 0; k < welded_positions_.size(); ++k)
    welded_positions_[k] = positions[welded_.map.welded_to_file[k]];
  const std::vector<Vec3f> n = vertex_normals(welded_positions_, welded_.triangles);
  for (std::size_t i = 0; i < out_.size(); ++i) out_[i] = n[welded_.map.file_to_welded[i]];
  return out_;
}

void append_number(std::string& out, float v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v == 0.0f ? 0.0f : v);  // no "-0"
  out.append(buf, r.ptr);
}

void append_number(std::string& out, double v) {
  char buf[40];
  auto r = std::to_chars(buf, buf + sizeof buf, v == 0.0 ? 0.0 : v);
  out.append(buf, r.ptr);
}

namespace {

void put_be32(char* dst, std::uint32_t u) {
  for (int i = 0; i < 4; ++i) dst[i] = char((u >> (24 - 8 * i)) & 0xff);
}
void put_be_float(char* dst, float f) { put_be32(dst, std::bit_cast<std::uint32_t>(f)); }

class MddWriter final : public AnimationWriter {
 public:
  MddWriter(const std::filesystem::path& path, std::size_t points, const AnimationOptions& o)
      : file_(path), points_(points), frames_(o.frame_count) {
    std::string head(8 + 4 * frames_, '\0');
    put_be32(head.data(), std::uint32_t(frames_));
    put_be32(head.data() + 4, std::uint32_t(points_));
    for (std::size_t i = 0; i < frames_; ++i) put_be_float(head.data() + 8 + 4 * i, float(double(i) / o.fps));
    file_.write(head);
    buffer_.resize(points_ * 12);
  }
  void write_frame(std::span<const Vec3f> p) override {
    if (p.size() != points_) throw std::invalid_argument("MDD writer: wrong number of points");
    if (written_ == frames_) throw std::invalid_argument("MDD writer: more frames than announced");
    char* b = buffer_.data();
    for (const Vec3f& v : p) {
      put_be_float(b, v.x());
      put_be_float(b + 4, v.y());
      put_be_float(b + 8, v.z());
      b += 12;
    }
    file_.write(std::string_view(buffer_.data(), buffer_.size()));
    ++written_;
  }
  void close() override {
    if (written_ != frames_)
      throw InputError(file_.target().string(), "", "MDD: " + std::to_string(written_) + " frames written of the " +
                                                        std::to_string(frames_) + " announced");
    file_.commit();
  }

 private:
  StagedFile file_;
  std::size_t points_, frames_, written_ = 0;
  std::vector<char> buffer_;
};

class Pc2Adaptor final : public AnimationWriter {
 public:
  Pc2Adaptor(const std::filesystem::path& path, const Mesh& rest, const AnimationOptions& o)
      : path_(path), frames_(o.frame_count),
        writer_(path, std::uint32_t(rest.vertex_count()), 0.0f, 1.0f) {}
  void write_frame(std::span<const Vec3f> p) override {
    if (writer_.frame_count() == frames_) throw std::invalid_argument("PC2 writer: more frames than announced");
    writer_.write_frame(p);
  }
  void close() override {
    if (writer_.frame_count() != frames_)
      throw InputError(path_.string(), "", "PC2: " + std::to_string(writer_.frame_count()) + " frames written of the " +
                                               std::to_string(frames_) + " announced");
    writer_.close();
  }

 private:
  std::filesystem::path path_;
  std::size_t frames_;
  Pc2Writer writer_;
};

}  // namespace

std::unique_ptr<AnimationWriter> make_mdd_writer(const std::filesystem::path& path, const Mesh& rest,
                                                 const AnimationOptions& options) {
  return std::make_unique<MddWriter>(path, rest.vertex_count(), options);
}

}  // namespace detail

std::unique_ptr<AnimationWriter> open_animation_writer(const std::filesystem::path& path, const Mesh& rest,
                                                       const AnimationOptions& o) {
  const AnimationFormat format = animation_format_of(path);
  const std::string file = path.string();
  if (rest.vertex_count() == 0) throw InputError(file, "", "the mesh has no vertices");
  if (o.frame_count == 0) throw InputError(file, "", "no frames to write");
  if (!(o.fps > 0) || !std::isfinite(o.fps)) throw InputError(file, "", "the frame rate must be positive");
  if (o.frame_count > 0x7fffffff || rest.vertex_count() > 0x7fffffff)
    throw InputError(file, "", "too many frames or vertices for the format");
  if (o.up_axis != 'Y' && o.up_axis != 'Z') throw InputError(file, "", "up axis must be Y or Z");
  switch (format) {
    case AnimationFormat::kPc2: return std::make_unique<detail::Pc2Adaptor>(path, rest, o);
    case AnimationFormat::kMdd: return detail::make_mdd_writer(path, rest, o);
    case AnimationFormat::kUsda: return detail::make_usda_writer(path, rest, o);
    case AnimationFormat::kGlb: {
      if (o.keys == 1) throw InputError(file, "", "--keys needs at least 2 key frames (first and last)");
      if (o.keys > o.frame_count)
        throw InputError(file, "", "--keys " + std::to_string(o.keys) + " is more than the clip's " +
                                       std::to_string(o.frame_count) + " frames");
      const std::size_t targets = o.keys ? o.keys : o.frame_count;
      if (targets > kMaxGlbTargets)
        throw InputError(file, "", std::to_string(targets) + " morph targets are more than glTF output keeps (" +
                                       std::to_string(kMaxGlbTargets) + "); pass --keys N");
      if (rest.triangle_count() == 0) throw InputError(file, "", "the mesh has no triangles");
      return detail::make_glb_writer(path, rest, o);
    }
  }
  throw InputError(file, "", "unknown animation format");
}

}  // namespace boneless::runtime
