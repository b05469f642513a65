// Retargeting marker streams into model space (DESIGN.md: mocap_io::Retarget).
//
//   model = S * (R_up * (unit_scale * file))
//
// unit_scale converts file units to model units (C3D POINT:UNITS to metres by default; an
// explicit scale for BVH, which states no units); R_up turns the file's up axis (detected or
// given) onto the model's; S is a similarity (Umeyama: scale, rotation, translation) that maps
// the first frame in which every bound marker is valid onto the bound rest vertices. Short gaps
// are filled by linear interpolation inside a look-ahead window; longer gaps, and gaps at the
// start or end of the clip, stay invalid (the solver frees those markers).
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/axis.h"
#include "core/types.h"
#include "mocap_io/marker_stream.h"
#include "mocap_io/motion_transfer.h"

namespace boneless::mocap {

// Metres per file unit for "mm", "cm", "dm", "m", "in", "ft" (case-insensitive, blanks and
// NULs ignored, "mete"/"meter(s)"/"metre(s)" as m); nullopt for anything else (including "").
std::optional<double> meters_per_unit(std::string_view units);

// Up axis of a stream: in each of up to `samples` evenly spread frames with >= 3 valid markers,
// the axis of largest extent gets a vote (a body is taller than it is wide, whatever it does
// over the whole clip); the sign is that of the median height when the floor is near 0, else
// the side the markers' mean lies on (more markers sit above the body's mid-height).
// Returns +Y when no frame has 3 valid markers.
SignedAxis detect_up_axis(MarkerStream& stream, int samples = 32);

struct Similarity {
  double scale = 1.0;
  Mat3d rotation = Mat3d::Identity();
  Vec3d translation = Vec3d::Zero();
  Vec3d apply(const Vec3d& p) const { return scale * (rotation * p) + translation; }
  // this * other (apply other first).
  Similarity compose(const Similarity& other) const;
  // The similarity that undoes this one (scale must not be 0).
  Similarity inverse() const;
};

// Least-squares similarity (Umeyama 1991, via Eigen::umeyama) mapping `from` onto `to`;
// rigid (scale 1) when with_scale is false. nullopt with fewer than 3 pairs, different sizes,
// or points that are (nearly) collinear.
std::optional<Similarity> fit_similarity(std::span<const Vec3d> from, std::span<const Vec3d> to, bool with_scale = true);

// Reads a stream and fills short gaps: a marker invalid for at most `max_gap` consecutive
// frames, with valid samples on both sides, is interpolated linearly. Keeps a window of
// 2 * max_gap + 1 frames (memory does not grow with the clip); sequential reads cost one
// stream read per frame.
class GapFiller {
 public:
  GapFiller(MarkerStream& stream, int max_gap);
  // Frame `frame` with short gaps filled; filled[m] = 1 where marker m was interpolated.
  void read(std::int64_t frame, MarkerFrame& out, std::vector<std::uint8_t>* filled = nullptr);
  MarkerStream& stream() { return stream_; }
  const MarkerStream& stream() const { return stream_; }

 private:
  const MarkerFrame& get(std::int64_t frame);
  MarkerStream& stream_;
  int max_gap_;
  std::deque<std::pair<std::int64_t, MarkerFrame>> cache_;
};

// A stream label anchored at a rest-pose point in model space: what the retargeter fits the clip
// onto. It is not the rig's MarkerBinding (core/marker_binding.h, a name and a file vertex): the
// caller resolves that binding's vertex to its rest position, and bind_to_skin may re-anchor a
// BVH joint's label onto a synthesised skin point ("<joint>@skin") the rig never names.
struct MarkerAnchor {
  std::string label;  // marker label in the stream
  Vec3f rest;         // bound vertex in model space, rest pose
};

struct RetargetOptions {
  std::optional<double> unit_scale;       // file -> model units; default meters_per_unit(units) or 1
  std::optional<SignedAxis> up_axis;      // file's up; default detect_up_axis
  SignedAxis model_up{1, 1};              // the model's up (+Y)
  bool align = true;                      // Umeyama onto the bound rest vertices
  bool align_scale = true;                // similarity (true) or rigid (false)
  // Share of the bound markers the alignment is fitted on, the closest to their vertices (least
  // trimmed squares); 1 fits on all. Below 1 when some markers may sit far from their vertex: a
  // T-posed BVH arm mapped onto an A-posed mesh otherwise shrinks the whole fit (measured on
  // walk.bvh: feet 2.6 of 16.7 units off). On 85_02's C3D map, 0.6 folded more than 1.
  double align_keep = 1.0;
  // The frame the alignment is fitted on (the frame `boneless map` fitted the map on); default:
  // the first frame where every bound marker is valid, else the one with most valid (>= 3).
  std::optional<std::int64_t> align_frame;
  int max_gap = 12;                       // frames filled by interpolation; 0 disables filling
  // Carry the subject's motion to the character's proportions instead of pinning the character to
  // the subject's positions (motion_transfer.h): calibrated on the alignment frame and on
  // transfer.samples frames of the clip. Needs the alignment; without one it stays off
  // (motion_transfer() is null).
  bool transfer_motion = false;
  MotionTransferOptions transfer;
};

struct RetargetFrame {
  double time = 0.0;
  std::vector<Vec3f> targets;             // one per binding, model space
  std::vector<std::uint8_t> valid;
  std::vector<std::uint8_t> filled;       // 1 where interpolated
};

class Retargeter {
 public:
  // Throws InputError (naming the label) when a binding's label is not in the stream, or when
  // unit_scale is not positive.
  Retargeter(MarkerStream& stream, std::vector<MarkerAnchor> bindings, RetargetOptions options = {});

  std::int64_t frame_count() const { return gaps_.stream().frame_count(); }
  // The whole file -> model transform.
  const Similarity& transform() const { return transform_; }
  SignedAxis up_axis() const { return up_; }
  double unit_scale() const { return unit_scale_; }
  // Frame used for the alignment (-1 when none was possible), and notes on fallbacks taken.
  std::int64_t alignment_frame() const { return alignment_frame_; }
  const std::vector<std::string>& warnings() const { return warnings_; }

  // Targets of `frame`: the aligned positions, or with transfer_motion the transferred ones.
  void read(std::int64_t frame, RetargetFrame& out);
  // The motion transfer in use (null when transfer_motion is off or could not be calibrated).
  const MotionTransfer* motion_transfer() const { return transfer_.get(); }

 private:
  void calibrate_transfer(const MotionTransferOptions& options);
  GapFiller gaps_;
  std::vector<MarkerAnchor> bindings_;
  std::vector<std::size_t> marker_of_;
  Similarity transform_;
  SignedAxis up_;
  double unit_scale_ = 1.0;
  std::int64_t alignment_frame_ = -1;
  std::vector<std::string> warnings_;
  MarkerFrame frame_;
  std::vector<std::uint8_t> filled_;
  std::unique_ptr<MotionTransfer> transfer_;
};

class BvhMarkerStream;

// A BVH joint is a bone's pivot inside the body, while a rig marker is a skin vertex: bound as
// they are, every marker vertex is pulled onto its joint's centre, a dent as deep as the limb is
// thick. This adds to `stream`, for each binding whose label is a joint, a skin point riding
// rigidly on that joint where the binding's rest vertex lies in the alignment frame (carried into
// the file's space by the transform a Retargeter with `options` fits on the joints), and returns
// the bindings with those points' labels ("<joint>@skin"). In the alignment frame the points then
// land on the rest vertices exactly. A binding whose rest vertex lies farther from its aligned
// joint than max_offset_fraction of the bound vertices' extent along the model's up (a map that
// missed, e.g. a T-posed arm on an A-posed mesh) stays on the joint: the joint's rotation would
// swing so long an offset around. Bindings that are not joints, or a clip no frame of which can
// be aligned, stay as they are too.
std::vector<MarkerAnchor> bind_to_skin(BvhMarkerStream& stream, std::vector<MarkerAnchor> bindings,
                                        const RetargetOptions& options, double max_offset_fraction = 0.05);

}  // namespace boneless::mocap
