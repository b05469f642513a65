// MarkerStream over a BVH file: one marker per joint (End Sites excluded) at its world
// position by forward kinematics, plus optional skin-attached points: an offset held rigidly in
// a joint's frame (a vertex riding on that joint). Positions are in the file's units, which BVH
// does not state (units() is ""); scale them in retargeting. Every marker is always valid.
#pragma once

#include <Eigen/Geometry>

#include "mocap_io/bvh_reader.h"
#include "mocap_io/marker_stream.h"

namespace boneless::mocap {

class BvhMarkerStream final : public MarkerStream {
 public:
  // Throws InputError when the file is not a readable BVH.
  explicit BvhMarkerStream(const std::filesystem::path& path);
  explicit BvhMarkerStream(BvhReader reader);

  // Adds a marker `label` at `offset` in the frame of joint `joint` (name, as in the file).
  // Throws InputError when no joint has that name.
  void add_skin_point(const std::string& joint, const Vec3d& offset, const std::string& label);
  // Same, with the point given in world coordinates of the rest pose (all channels 0).
  void add_skin_point_at_rest(const std::string& joint, const Vec3d& rest_position, const std::string& label);
  // Same, with the point given in world coordinates of the pose in `frame` (0 <= frame <
  // frame_count(); InputError from the reader otherwise).
  void add_skin_point_at_frame(const std::string& joint, const Vec3d& position, std::int64_t frame, const std::string& label);

  const std::vector<std::string>& labels() const override { return labels_; }
  double rate() const override;
  const std::string& units() const override { return units_; }
  std::int64_t frame_count() const override { return reader_.info().frames; }
  void read(std::int64_t frame, MarkerFrame& out) override;
  using MarkerStream::read;

  const BvhReader& reader() const { return reader_; }
  // Whether a joint (not an End Site) is called `name`.
  bool has_joint(const std::string& name) const;
  // Per marker (labels() order): the index of the marker of its parent joint (a skin point's:
  // its own joint's), -1 for the root.
  std::vector<int> marker_parents() const;

 private:
  int find_joint(const std::string& name) const;   // joint (not End Site) index, -1 if none
  int joint_index(const std::string& name) const;  // same, InputError if none

  BvhReader reader_;
  std::vector<int> joints_;  // joint index of each joint marker
  struct Skin {
    int joint;
    Vec3d offset;
  };
  std::vector<Skin> skin_;
  std::vector<std::string> labels_;
  std::string units_;
  std::vector<double> channels_;
  std::vector<Eigen::Isometry3d> world_;
};

}  // namespace boneless::mocap
