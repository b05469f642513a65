// The glue the player needs and no module may hold (DESIGN.md: solver, mocap_io and runtime
// never see each other): a runtime::FrameSource that reads a mocap clip, retargets it into the
// rig's model space and decodes every frame with the solver.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mocap_io/live_marker_stream.h"
#include "mocap_io/marker_stream.h"
#include "mocap_io/retarget.h"
#include "runtime/frame_source.h"
#include "solver/decoder.h"
#include "solver/rig.h"

namespace boneless::pipeline {

struct ClipSourceOptions {
  mocap::RetargetOptions retarget;
  solver::DecoderSettings decoder;
  // The alignment frame the rig stores (the frame its marker map was fitted on), used when
  // retarget.align_frame is not given and the frame lies inside this clip.
  std::optional<std::int64_t> stored_align_frame;
  std::int64_t first_frame = 0;  // range of the clip to play, end exclusive (clamped)
  std::int64_t end_frame = -1;   // -1: to the end
  double output_fps = 0;         // > 0: resample the clip to this rate (nearest frame)
  // output_fps 0 and this > 0: a clip faster than this plays at its rate divided by the
  // smallest integer that brings it to this or below (60 Hz -> 30, 100 Hz -> 25), i.e. every
  // k-th clip frame, evenly spaced in time.
  double max_output_fps = 0;
  // Turn the output so the clip's up (its gravity, carried into model space by the retargeter)
  // is +y, the renderer's up, when it is another axis: a z-up character (CesiumMan) then stands
  // on the ground instead of lying beside it. Off for exports, which keep model space.
  bool upright = true;
  // Skin markers (a C3D file): carry the subject's motion to the character's proportions
  // (mocap_io/motion_transfer.h, calibrated on the alignment frame and 64 frames of the clip)
  // instead of pinning the character to another person's marker positions (issue 15: on 85_02
  // an edge stretched 42x that way). BVH joints, bound to skin points, keep their positions.
  bool transfer_motion = true;
  // With the transfer: a marker whose transferred target the body still cannot reach gives way
  // beyond this misfit (DecoderSettings::soft_misfit, fraction of the diagonal; the decode report
  // lists it per marker in marker_miss) unless decoder.soft_misfit is set. 85_02, whole clip:
  // squash 3.66x -> 2.36x, frames with a fold 16 % -> 7.7 % (BENCHMARKS.md, issue 15).
  double capture_soft_misfit = 0.003;
};

// Per frame, what the decoder said (for --stats and the exit summary).
struct DecodeRecord {
  double energy_opt = 0;
  int iterations = 0;
  std::uint32_t markers_free = 0;
  bool fell_back = false;
  double packet_to_frame_ms = -1;  // live input: the packet's arrival to its decoded frame
};

// Parses "A:B" (0-based, B exclusive; either side may be empty) into the options' range.
// Throws InputError naming `--frames` for anything else.
void parse_frame_range(const std::string& text, ClipSourceOptions& options);

class ClipSource : public runtime::FrameSource {
 public:
  // Opens the clip and binds each rig marker to the stream label of the same name (exact,
  // else the part after a "Subject:" prefix, else case-insensitive). Rig markers the clip
  // lacks are solved as free vertices every frame (listed in warnings()). Throws InputError
  // when no marker matches, or the clip is unreadable.
  ClipSource(std::shared_ptr<const solver::Rig> rig, const std::filesystem::path& clip, ClipSourceOptions options);
  // The same over an open stream (live input: mocap::LiveMarkerStream); `name` stands for the
  // clip file in messages ("127.0.0.1:22223"). Frame k of a live stream is the newest frame.
  ClipSource(std::shared_ptr<const solver::Rig> rig, std::unique_ptr<mocap::MarkerStream> stream,
             const std::filesystem::path& name, ClipSourceOptions options);

  std::size_t frame_count() const override { return count_; }
  double frame_rate() const override { return output_rate_; }
  // Clip frame shown as output frame `index`.
  std::int64_t clip_frame(std::size_t index) const;
  void produce(std::size_t index, runtime::SourceFrame& out) override;
  BoundingBox bounds() const override { return bounds_; }
  std::string frame_label(std::size_t index) const override;
  // Height of the floor in the output frame (+y up): the lowest the markers go, less how far the
  // lowest marker sits above the mesh's lowest point at rest.
  float ground_height() const { return ground_; }
  // Output frame <- model space: identity, or the quarter or half turn of ClipSourceOptions::upright.
  const Eigen::Matrix3f& output_rotation() const { return output_rotation_; }

  // What the user should hear about the clip: the reader's warnings (C3D / BVH info().warnings,
  // each prefixed with the file name, e.g. a truncated file's frame count), then the binding's and
  // the retargeter's. Commands print one line each to stderr and put them in their JSON reports.
  const std::vector<std::string>& warnings() const { return warnings_; }
  const std::vector<DecodeRecord>& records() const { return records_; }
  // The live stream when the source reads one (its drop and latency statistics), else null.
  const mocap::LiveMarkerStream* live() const { return live_; }
  // The soft-marker misfit the decoder uses (DecoderSettings::soft_misfit; capture_soft_misfit with
  // the motion transfer): decode this source's targets with it to reproduce its frames.
  double soft_misfit() const { return soft_misfit_; }
  const solver::Rig& rig() const { return *rig_; }
  std::size_t matched_markers() const { return matched_; }

 private:
  void retarget_frame(std::int64_t frame);

  std::shared_ptr<const solver::Rig> rig_;
  std::unique_ptr<mocap::MarkerStream> stream_;
  const mocap::LiveMarkerStream* live_ = nullptr;
  double soft_misfit_ = 0;
  std::unique_ptr<mocap::Retargeter> retargeter_;
  solver::Decoder decoder_;
  std::vector<int> binding_of_marker_;  // rig marker -> retargeter binding, or -1
  std::int64_t first_ = 0, end_ = 0;
  std::size_t count_ = 0;
  double rate_ = 30.0, output_rate_ = 30.0;
  std::size_t matched_ = 0;
  BoundingBox bounds_;
  float ground_ = 0.0f;
  Eigen::Matrix3f output_rotation_ = Eigen::Matrix3f::Identity();
  bool rotate_ = false;
  std::vector<std::string> warnings_;
  std::vector<DecodeRecord> records_;
  mocap::RetargetFrame frame_;
  std::vector<Vec3f> targets_;
  std::vector<std::uint8_t> valid_;
};

}  // namespace boneless::pipeline
