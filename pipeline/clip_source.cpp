#include "pipeline/clip_source.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/text_reader.h"
#include "core/error.h"
#include "mocap_io/bvh_stream.h"
#include "mocap_io/c3d_stream.h"

namespace boneless::pipeline {

namespace {


std::string after_prefix(const std::string& label) {
  auto colon = label.rfind(':');
  return colon == std::string::npos ? label : label.substr(colon + 1);
}

// Index of the stream label that names `marker`, or -1.
int find_label(const std::vector<std::string>& labels, const std::string& marker) {
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (labels[i] == marker) return int(i);
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (after_prefix(labels[i]) == marker) return int(i);
  const std::string m = detail::to_lower(marker);
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (detail::to_lower(after_prefix(labels[i])) == m) return int(i);
  return -1;
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

void parse_frame_range(const std::string& text, ClipSourceOptions& options) {
  if (text.empty()) return;
  auto colon = text.find(':');
  auto bad = [&] { return InputError("--frames", "", "expected A:B (0-based, B exclusive), got '" + text + "'"); };
  if (colon == std::string::npos) throw bad();
  auto parse = [&](std::string_view s, std::int64_t fallback) {
    if (s.empty()) return fallback;
    std::int64_t v = 0;
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || p != s.data() + s.size() || v < 0) throw bad();
    return v;
  };
  std::string_view all(text);
  options.first_frame = parse(all.substr(0, colon), 0);
  options.end_frame = parse(all.substr(colon + 1), -1);
  if (options.end_frame >= 0 && options.end_frame <= options.first_frame) throw bad();
}

ClipSource::ClipSource(std::shared_ptr<const solver::Rig> rig, const std::filesystem::path& clip,
                       ClipSourceOptions options)
    : ClipSource(std::move(rig), mocap::open_marker_stream(clip), clip, std::move(options)) {}

ClipSource::ClipSource(std::shared_ptr<const solver::Rig> rig, std::unique_ptr<mocap::MarkerStream> stream,
                       const std::filesystem::path& clip, ClipSourceOptions options)
    : rig_(std::move(rig)), stream_(std::move(stream)), decoder_(rig_, options.decoder) {
  live_ = dynamic_cast<const mocap::LiveMarkerStream*>(stream_.get());
  soft_misfit_ = options.decoder.soft_misfit;
  // The reader's own warnings first (a truncated file, a header that disagrees with its
  // parameters): every command that plays or exports the clip passes them on to the user.
  const std::vector<std::string>* reader_warnings = nullptr;
  if (auto* c3d = dynamic_cast<const mocap::C3dMarkerStream*>(stream_.get())) reader_warnings = &c3d->reader().info().warnings;
  if (auto* bvh = dynamic_cast<const mocap::BvhMarkerStream*>(stream_.get())) reader_warnings = &bvh->reader().info().warnings;
  if (reader_warnings)
    for (const auto& w : *reader_warnings) warnings_.push_back(clip.filename().string() + ": " + w);
  const auto& labels = stream_->labels();
  std::vector<mocap::MarkerAnchor> bindings;
  binding_of_marker_.assign(rig_->marker_count(), -1);
  std::vector<std::string> missing;
  for (std::size_t k = 0; k < rig_->marker_count(); ++k) {
    int label = find_label(labels, rig_->markers[k].name);
    if (label < 0) {
      missing.push_back(rig_->markers[k].name);
      continue;
    }
    binding_of_marker_[k] = int(bindings.size());
    bindings.push_back({labels[label], rig_->mesh.positions[rig_->markers[k].file_vertex]});
  }
  matched_ = bindings.size();
  if (bindings.size() < 3)
    throw InputError(clip.string(), "",
                     "only " + std::to_string(bindings.size()) + " of the rig's " +
                         std::to_string(rig_->marker_count()) +
                         " markers are labels of this clip (at least 3 are needed to place the character)");
  if (!missing.empty()) {
    std::string list;
    for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m;
    warnings_.push_back("markers not in the clip, solved as free vertices: " + list);
  }
  if (const auto& k = options.stored_align_frame; k && !options.retarget.align_frame) {
    if (*k < stream_->frame_count())
      options.retarget.align_frame = *k;
    else
      warnings_.push_back("the rig's alignment frame " + std::to_string(*k) + " is outside " + clip.string() + " (" +
                          std::to_string(stream_->frame_count()) + " frames): aligned on the clip's own frame");
  }
  if (const auto& k = options.retarget.align_frame; k && (*k < 0 || *k >= stream_->frame_count()))
    throw InputError("--align-frame", "", "frame " + std::to_string(*k) + " is outside " + clip.string() + " (" +
                                              std::to_string(stream_->frame_count()) + " frames)");
  // A BVH joint sits inside the body and the skeleton's pose may differ from the mesh's (a
  // T-pose on an A-posed mesh): align on the joints mapped closest, and let each well-mapped
  // rig marker vertex ride on the skin beside its joint.
  if (auto* bvh = dynamic_cast<mocap::BvhMarkerStream*>(stream_.get())) {
    options.retarget.align_keep = 0.6;
    bindings = mocap::bind_to_skin(*bvh, std::move(bindings), options.retarget);
  }
  if (options.transfer_motion && dynamic_cast<const mocap::C3dMarkerStream*>(stream_.get())) {
    options.retarget.transfer_motion = true;
    if (options.decoder.soft_misfit == 0) decoder_.set_soft_misfit(options.capture_soft_misfit);
    soft_misfit_ = options.decoder.soft_misfit == 0 ? options.capture_soft_misfit : options.decoder.soft_misfit;
  }
  retargeter_ = std::make_unique<mocap::Retargeter>(*stream_, std::move(bindings), options.retarget);
  for (const auto& w : retargeter_->warnings()) warnings_.push_back(w);

  const std::int64_t n = stream_->frame_count();
  first_ = std::min<std::int64_t>(options.first_frame, n);
  end_ = options.end_frame < 0 ? n : std::min<std::int64_t>(options.end_frame, n);
  if (end_ <= first_) throw InputError(clip.string(), "", "the frame range holds no frame (the clip has " + std::to_string(n) + ")");
  rate_ = stream_->rate() > 0 ? stream_->rate() : 30.0;
  if (stream_->rate() <= 0) warnings_.push_back("the clip states no frame rate; playing at 30 fps");
  output_rate_ = rate_;
  if (options.output_fps > 0)
    output_rate_ = options.output_fps;
  else if (options.max_output_fps > 0 && rate_ > options.max_output_fps * (1 + 1e-9))
    output_rate_ = rate_ / std::ceil(rate_ / options.max_output_fps - 1e-9);
  count_ = std::max<std::size_t>(1, std::size_t(double(end_ - first_) * output_rate_ / rate_));

  if (options.upright) {
    // The clip's up in model space, snapped to the nearest signed axis (a few degrees of fit
    // rotation must not tilt the picture).
    const Vec3d up = retargeter_->transform().rotation * retargeter_->up_axis().vector();
    int axis = 0;
    for (int a = 1; a < 3; ++a)
      if (std::abs(up[a]) > std::abs(up[axis])) axis = a;
    Vec3f snapped = Vec3f::Zero();
    snapped[axis] = up[axis] < 0 ? -1.0f : 1.0f;
    if (snapped != Vec3f::UnitY()) {
      rotate_ = true;
      output_rotation_ = Eigen::Quaternionf::FromTwoVectors(snapped, Vec3f::UnitY()).toRotationMatrix();
      warnings_.push_back("the clip's up is the model's " + std::string(snapped[axis] < 0 ? "-" : "+") +
                          char('x' + axis) + " axis: shown turned so it is up");
    }
  }
  // Camera and ground: the box of the targets over a sample of the frames, padded by the
  // character's own size (markers sit on the skin, the mesh reaches past them).
  const int samples = int(std::min<std::int64_t>(live_ ? 1 : 48, end_ - first_));  // a live read waits for a frame
  for (int s = 0; s < samples; ++s) {
    std::int64_t f = first_ + (end_ - first_ - 1) * s / std::max(1, samples - 1);
    retargeter_->read(f, frame_);
    for (std::size_t i = 0; i < frame_.targets.size(); ++i)
      if (frame_.valid[i]) bounds_.extend(output_rotation_ * frame_.targets[i]);
  }
  std::vector<Vec3f> rest_out(rig_->mesh.positions.size());
  for (std::size_t i = 0; i < rest_out.size(); ++i) rest_out[i] = output_rotation_ * rig_->mesh.positions[i];
  BoundingBox rest = bounding_box(rest_out);
  float lowest_rest_marker = std::numeric_limits<float>::infinity();
  for (std::size_t k = 0; k < rig_->marker_count(); ++k)
    if (binding_of_marker_[k] >= 0)
      lowest_rest_marker = std::min(lowest_rest_marker, rest_out[rig_->markers[k].file_vertex].y());
  ground_ = bounds_.empty() ? rest.min.y() : bounds_.min.y() - (lowest_rest_marker - rest.min.y());
  if (!bounds_.empty()) {
    Vec3f pad = Vec3f::Constant(0.05f * rest.diagonal());
    bounds_.min -= pad;
    bounds_.max += pad;
    bounds_.min.y() = ground_;  // the player puts the floor at the bottom of the box
  }
  records_.reserve(std::size_t(std::min<std::int64_t>(end_ - first_, 1 << 16)));  // a live stream may be long
}

void ClipSource::retarget_frame(std::int64_t frame) {
  retargeter_->read(frame, frame_);
  targets_.resize(rig_->marker_count());
  valid_.assign(rig_->marker_count(), 0);
  for (std::size_t k = 0; k < rig_->marker_count(); ++k) {
    int b = binding_of_marker_[k];
    if (b < 0) continue;
    targets_[k] = frame_.targets[b];
    valid_[k] = frame_.valid[b];
  }
}

std::string ClipSource::frame_label(std::size_t index) const {
  const std::int64_t f = clip_frame(index);
  return f == std::int64_t(index) ? std::string() : "clip frame " + std::to_string(f);
}

std::int64_t ClipSource::clip_frame(std::size_t index) const {
  std::int64_t f = first_ + std::int64_t(std::llround(double(index) * rate_ / output_rate_));
  return std::min(f, end_ - 1);
}

void ClipSource::produce(std::size_t index, runtime::SourceFrame& out) {
  auto t0 = std::chrono::steady_clock::now();
  retarget_frame(clip_frame(index));
  double stream_ms = ms_since(t0);
  const solver::FrameReport& report = decoder_.decode(targets_, valid_);
  auto positions = decoder_.positions();
  out.positions.assign(positions.begin(), positions.end());
  out.markers.clear();
  for (std::size_t k = 0; k < targets_.size(); ++k)
    if (valid_[k]) out.markers.push_back(targets_[k]);
  if (rotate_) {
    for (Vec3f& p : out.positions) p = output_rotation_ * p;
    for (Vec3f& p : out.markers) p = output_rotation_ * p;
  }
  out.timings_ms = {{"stream", stream_ms}, {"decode", report.ms_total}};
  DecodeRecord r{report.energy_opt, report.iterations, report.markers_free, report.fell_back};
  if (live_) {
    r.packet_to_frame_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - live_->last_arrival()).count();
    out.timings_ms.push_back({"packet_to_frame", r.packet_to_frame_ms});
  }
  if (index < records_.size())
    records_[index] = r;
  else {
    records_.resize(index);
    records_.push_back(r);
  }
}

}  // namespace boneless::pipeline
