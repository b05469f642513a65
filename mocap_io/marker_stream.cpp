// MarkerStream implementations over C3D and BVH (DESIGN.md: data flow of one frame).
#include "mocap_io/marker_stream.h"

#include <algorithm>
#include <cctype>

#include "core/error.h"
#include "mocap_io/bvh_kinematics.h"
#include "mocap_io/bvh_stream.h"
#include "mocap_io/c3d_stream.h"

namespace boneless::mocap {

C3dMarkerStream::C3dMarkerStream(const std::filesystem::path& path) : C3dMarkerStream(C3dReader(path)) {}

C3dMarkerStream::C3dMarkerStream(C3dReader reader) : reader_(std::move(reader)) {
  labels_ = reader_.info().labels;
  for (std::size_t i = 0; i < labels_.size(); ++i)
    if (labels_[i].empty()) labels_[i] = "point" + std::to_string(i + 1);
}

void C3dMarkerStream::read(std::int64_t frame, MarkerFrame& out) {
  reader_.read_frame(frame, frame_);
  const double r = reader_.info().rate;
  out.time = r > 0 ? static_cast<double>(frame) / r : 0.0;
  out.positions = frame_.xyz;
  out.valid = frame_.valid;
}

BvhMarkerStream::BvhMarkerStream(const std::filesystem::path& path) : BvhMarkerStream(BvhReader(path)) {}

BvhMarkerStream::BvhMarkerStream(BvhReader reader) : reader_(std::move(reader)) {
  joints_ = reader_.info().joint_indices();
  for (int j : joints_) labels_.push_back(reader_.info().joints[static_cast<std::size_t>(j)].name);
}

int BvhMarkerStream::find_joint(const std::string& name) const {
  const auto& js = reader_.info().joints;
  for (std::size_t j = 0; j < js.size(); ++j)
    if (!js[j].end_site && js[j].name == name) return static_cast<int>(j);
  return -1;
}

int BvhMarkerStream::joint_index(const std::string& name) const {
  const int j = find_joint(name);
  if (j < 0) throw InputError(reader_.name(), "", "no joint named '" + name + "' for skin point");
  return j;
}

bool BvhMarkerStream::has_joint(const std::string& name) const { return find_joint(name) >= 0; }

std::vector<int> BvhMarkerStream::marker_parents() const {
  const auto& js = reader_.info().joints;
  std::vector<int> marker_of_joint(js.size(), -1);
  for (std::size_t m = 0; m < joints_.size(); ++m) marker_of_joint[static_cast<std::size_t>(joints_[m])] = int(m);
  std::vector<int> out;
  for (int j : joints_) {
    int p = js[static_cast<std::size_t>(j)].parent;
    while (p >= 0 && marker_of_joint[static_cast<std::size_t>(p)] < 0) p = js[static_cast<std::size_t>(p)].parent;
    out.push_back(p < 0 ? -1 : marker_of_joint[static_cast<std::size_t>(p)]);
  }
  for (const Skin& s : skin_) out.push_back(marker_of_joint[static_cast<std::size_t>(s.joint)]);
  return out;
}

void BvhMarkerStream::add_skin_point(const std::string& joint, const Vec3d& offset, const std::string& label) {
  skin_.push_back({joint_index(joint), offset});
  labels_.push_back(label);
}

void BvhMarkerStream::add_skin_point_at_rest(const std::string& joint, const Vec3d& rest_position, const std::string& label) {
  const int j = joint_index(joint);
  const auto rest = rest_pose(reader_.info());
  add_skin_point(joint, rest[static_cast<std::size_t>(j)].inverse() * rest_position, label);
}

void BvhMarkerStream::add_skin_point_at_frame(const std::string& joint, const Vec3d& position, std::int64_t frame,
                                              const std::string& label) {
  const int j = joint_index(joint);
  reader_.read_channels(frame, channels_);
  forward_kinematics(reader_.info(), channels_, world_);
  add_skin_point(joint, world_[static_cast<std::size_t>(j)].inverse() * position, label);
}

double BvhMarkerStream::rate() const {
  const double ft = reader_.info().frame_time;
  return ft > 0 ? 1.0 / ft : 0.0;
}

void BvhMarkerStream::read(std::int64_t frame, MarkerFrame& out) {
  reader_.read_channels(frame, channels_);
  forward_kinematics(reader_.info(), channels_, world_);
  out.time = static_cast<double>(frame) * reader_.info().frame_time;
  out.positions.resize(labels_.size());
  out.valid.assign(labels_.size(), 1);
  std::size_t m = 0;
  for (int j : joints_) out.positions[m++] = world_[static_cast<std::size_t>(j)].translation().cast<float>();
  for (const Skin& s : skin_) out.positions[m++] = (world_[static_cast<std::size_t>(s.joint)] * s.offset).cast<float>();
}

std::unique_ptr<MarkerStream> open_marker_stream(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".c3d") return std::make_unique<C3dMarkerStream>(path);
  if (ext == ".bvh") return std::make_unique<BvhMarkerStream>(path);
  throw InputError(path.string(), "", "unknown motion file type '" + ext + "' (expected .c3d or .bvh)");
}

}  // namespace boneless::mocap
