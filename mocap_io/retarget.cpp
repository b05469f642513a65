// Retargeting: unit conversion, up axis, Umeyama similarity alignment (S. Umeyama, "Least-
// squares estimation of transformation parameters between two point patterns", PAMI 1991),
// gap filling. The solver (dissertation chapter 6) takes the resulting targets as the
// positions of its constrained marker vertices.
#include "mocap_io/retarget.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "core/error.h"
#include "mocap_io/bvh_stream.h"

namespace boneless::mocap {

std::optional<double> meters_per_unit(std::string_view units) {
  std::string u;
  for (char c : units)
    if (c != ' ' && c != '\0' && c != '\t') u += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (u == "mm" || u == "millimeter" || u == "millimeters" || u == "millimetre" || u == "millimetres") return 0.001;
  if (u == "cm" || u == "centimeter" || u == "centimeters") return 0.01;
  if (u == "dm") return 0.1;
  if (u == "m" || u == "mete" || u == "meter" || u == "meters" || u == "metre" || u == "metres") return 1.0;
  if (u == "in" || u == "inch" || u == "inches") return 0.0254;
  if (u == "ft" || u == "feet" || u == "foot") return 0.3048;
  return std::nullopt;
}

SignedAxis detect_up_axis(MarkerStream& stream, int samples) {
  const std::int64_t n = stream.frame_count();
  if (n <= 0 || samples <= 0) return {1, 1};
  int votes[3] = {0, 0, 0};
  std::vector<std::array<double, 3>> median_h, mean_minus_mid;
  MarkerFrame f;
  const std::int64_t count = std::min<std::int64_t>(samples, n);
  for (std::int64_t s = 0; s < count; ++s) {
    const std::int64_t k = count == 1 ? 0 : s * (n - 1) / (count - 1);
    stream.read(k, f);
    BoundingBox box;
    Vec3d sum = Vec3d::Zero();
    std::vector<Vec3f> pts;
    for (std::size_t m = 0; m < f.positions.size(); ++m)
      if (f.valid[m] && f.positions[m].allFinite()) {
        box.extend(f.positions[m]);
        sum += f.positions[m].cast<double>();
        pts.push_back(f.positions[m]);
      }
    if (pts.size() < 3) continue;
    const Vec3f e = box.extent();
    int a = 0;
    for (int c = 1; c < 3; ++c)
      if (e[c] > e[a]) a = c;
    ++votes[a];
    std::array<double, 3> med{}, mm{};
    for (int c = 0; c < 3; ++c) {
      std::vector<float> v;
      for (const auto& p : pts) v.push_back(p[c]);
      std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
      med[c] = v[v.size() / 2] / std::max(1e-12f, e[c]);
      mm[c] = (sum[c] / static_cast<double>(pts.size()) - 0.5 * (box.min[c] + box.max[c])) / std::max(1e-12f, e[c]);
    }
    median_h.push_back(med);
    mean_minus_mid.push_back(mm);
  }
  if (median_h.empty()) return {1, 1};
  int up = 0;
  for (int c = 1; c < 3; ++c)
    if (votes[c] > votes[up]) up = c;
  auto median_of = [&](const std::vector<std::array<double, 3>>& v) {
    std::vector<double> x;
    for (const auto& a : v) x.push_back(a[static_cast<std::size_t>(up)]);
    std::nth_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(x.size() / 2), x.end());
    return x[x.size() / 2];
  };
  const double h = median_of(median_h);  // median height in units of the body's extent
  int sign;
  if (std::fabs(h) > 0.1) sign = h > 0 ? 1 : -1;  // the floor is near 0 and the body on one side
  else sign = median_of(mean_minus_mid) >= 0 ? 1 : -1;
  return {up, sign};
}

Similarity Similarity::compose(const Similarity& o) const {
  Similarity r;
  r.scale = scale * o.scale;
  r.rotation = rotation * o.rotation;
  r.translation = scale * (rotation * o.translation) + translation;
  return r;
}

Similarity Similarity::inverse() const {
  Similarity r;
  r.scale = 1.0 / scale;
  r.rotation = rotation.transpose();
  r.translation = -(r.rotation * translation) / scale;
  return r;
}

std::optional<Similarity> fit_similarity(std::span<const Vec3d> from, std::span<const Vec3d> to, bool with_scale) {
  if (from.size() != to.size() || from.size() < 3) return std::nullopt;
  Eigen::Matrix3Xd a(3, from.size()), b(3, to.size());
  for (std::size_t i = 0; i < from.size(); ++i) {
    a.col(static_cast<Eigen::Index>(i)) = from[i];
    b.col(static_cast<Eigen::Index>(i)) = to[i];
  }
  // Degenerate (collinear or coincident) sources leave the rotation undetermined.
  const Eigen::Matrix3Xd centred = a.colwise() - a.rowwise().mean();
  const Eigen::JacobiSVD<Eigen::Matrix3Xd> svd(centred);
  const auto sv = svd.singularValues();
  if (!(sv[0] > 0) || sv[1] < 1e-9 * sv[0]) return std::nullopt;
  const Eigen::Matrix4d t = Eigen::umeyama(a, b, with_scale);
  if (!t.allFinite()) return std::nullopt;
  Similarity s;
  const Mat3d sr = t.topLeftCorner<3, 3>();
  s.scale = with_scale ? std::cbrt(sr.determinant()) : 1.0;
  if (!(s.scale > 0)) return std::nullopt;
  s.rotation = sr / s.scale;
  s.translation = t.topRightCorner<3, 1>();
  return s;
}

GapFiller::GapFiller(MarkerStream& stream, int max_gap) : stream_(stream), max_gap_(std::max(0, max_gap)) {}

const MarkerFrame& GapFiller::get(std::int64_t frame) {
  for (const auto& [k, f] : cache_)
    if (k == frame) return f;
  const std::size_t capacity = 2 * static_cast<std::size_t>(max_gap_) + 2;
  if (cache_.size() >= capacity) {
    // Reuse the oldest entry's storage.
    auto old = std::move(cache_.front());
    cache_.pop_front();
    old.first = frame;
    stream_.read(frame, old.second);
    cache_.push_back(std::move(old));
  } else {
    cache_.emplace_back(frame, MarkerFrame{});
    stream_.read(frame, cache_.back().second);
  }
  return cache_.back().second;
}

void GapFiller::read(std::int64_t frame, MarkerFrame& out, std::vector<std::uint8_t>* filled) {
  out = get(frame);
  const std::size_t n = out.positions.size();
  if (filled) filled->assign(n, 0);
  if (max_gap_ == 0) return;
  const std::int64_t last = stream_.frame_count() - 1;
  for (std::size_t m = 0; m < n; ++m) {
    if (out.valid[m]) continue;
    // Nearest valid sample on each side within the window.
    std::int64_t prev = -1, next = -1;
    Vec3f pp, pn;
    for (std::int64_t d = 1; d <= max_gap_ && frame - d >= 0; ++d) {
      const MarkerFrame& f = get(frame - d);
      if (m < f.valid.size() && f.valid[m]) {
        prev = frame - d;
        pp = f.positions[m];
        break;
      }
    }
    if (prev < 0) continue;
    for (std::int64_t d = 1; d <= max_gap_ && frame + d <= last; ++d) {
      const MarkerFrame& f = get(frame + d);
      if (m < f.valid.size() && f.valid[m]) {
        next = frame + d;
        pn = f.positions[m];
        break;
      }
    }
    if (next < 0 || next - prev - 1 > max_gap_) continue;
    const float t = static_cast<float>(frame - prev) / static_cast<float>(next - prev);
    out.positions[m] = pp + t * (pn - pp);
    out.valid[m] = 1;
    if (filled) (*filled)[m] = 1;
  }
}

Retargeter::Retargeter(MarkerStream& stream, std::vector<MarkerAnchor> bindings, RetargetOptions options)
    : gaps_(stream, options.max_gap), bindings_(std::move(bindings)) {
  const auto& labels = stream.labels();
  for (const auto& b : bindings_) {
    const auto it = std::find(labels.begin(), labels.end(), b.label);
    if (it == labels.end()) throw InputError("", "", "marker '" + b.label + "' of the marker map is not in the motion file");
    marker_of_.push_back(static_cast<std::size_t>(it - labels.begin()));
  }
  if (options.unit_scale) {
    if (!(*options.unit_scale > 0) || !std::isfinite(*options.unit_scale))
      throw InputError("", "", "unit scale must be a positive number");
    unit_scale_ = *options.unit_scale;
  } else if (auto m = meters_per_unit(stream.units())) {
    unit_scale_ = *m;
  } else {
    unit_scale_ = 1.0;
    warnings_.push_back("units '" + stream.units() + "' unknown; positions taken as model units");
  }
  up_ = options.up_axis ? *options.up_axis : detect_up_axis(stream);
  Similarity pre;
  pre.scale = unit_scale_;
  pre.rotation = Eigen::Quaterniond::FromTwoVectors(up_.vector(), options.model_up.vector()).toRotationMatrix();
  transform_ = pre;
  if (!options.align || bindings_.size() < 3) {
    if (options.align) warnings_.push_back("fewer than 3 bound markers: no similarity alignment");
    return;
  }
  // The given frame; else the first frame where every bound marker is valid, else the one with most
  // valid (>= 3).
  MarkerFrame f;
  std::int64_t best = -1;
  std::size_t best_count = 0;
  if (options.align_frame && (*options.align_frame < 0 || *options.align_frame >= stream.frame_count()))
    throw InputError("", "", "alignment frame " + std::to_string(*options.align_frame) + " is outside the clip's " +
                                 std::to_string(stream.frame_count()) + " frames");
  for (std::int64_t k = options.align_frame.value_or(0); k < stream.frame_count(); ++k) {
    stream.read(k, f);
    std::size_t c = 0;
    for (std::size_t m : marker_of_) c += f.valid[m] ? 1 : 0;
    if (c > best_count) {
      best_count = c;
      best = k;
    }
    if (c == marker_of_.size() || options.align_frame) break;
  }
  if (best < 0 || best_count < 3) {
    warnings_.push_back(options.align_frame ? "fewer than 3 bound markers valid in the alignment frame: no similarity alignment"
                                            : "no frame with 3 valid bound markers: no similarity alignment");
    return;
  }
  if (best_count < marker_of_.size())
    warnings_.push_back((options.align_frame ? std::string("not every bound marker is valid in the alignment frame; ")
                                             : std::string("no frame has every bound marker valid; ")) +
                        "aligned on frame " + std::to_string(best) + " (" + std::to_string(best_count) + " of " +
                        std::to_string(marker_of_.size()) + ")");
  stream.read(best, f);
  std::vector<Vec3d> from, to;
  for (std::size_t b = 0; b < marker_of_.size(); ++b)
    if (f.valid[marker_of_[b]]) {
      from.push_back(pre.apply(f.positions[marker_of_[b]].cast<double>()));
      to.push_back(bindings_[b].rest.cast<double>());
    }
  auto s = fit_similarity(from, to, options.align_scale);
  if (!s) {
    warnings_.push_back("bound markers of frame " + std::to_string(best) + " are collinear: no similarity alignment");
    return;
  }
  // Least trimmed squares: refit on the align_keep share of markers that sit closest, until that
  // set stops changing (see RetargetOptions::align_keep).
  const std::size_t keep =
      std::clamp<std::size_t>(std::size_t(std::ceil(options.align_keep * double(from.size()))), 3, from.size());
  std::vector<std::size_t> kept;
  for (int round = 0; round < 10 && keep < from.size(); ++round) {
    std::vector<std::pair<double, std::size_t>> r(from.size());
    for (std::size_t i = 0; i < from.size(); ++i) r[i] = {(s->apply(from[i]) - to[i]).squaredNorm(), i};
    std::sort(r.begin(), r.end());
    std::vector<std::size_t> next;
    for (std::size_t i = 0; i < keep; ++i) next.push_back(r[i].second);
    std::sort(next.begin(), next.end());
    if (next == kept) break;
    std::vector<Vec3d> f2, t2;
    for (std::size_t i : next) f2.push_back(from[i]), t2.push_back(to[i]);
    const auto refit = fit_similarity(f2, t2, options.align_scale);
    if (!refit) break;
    kept = std::move(next);
    s = refit;
  }
  transform_ = s->compose(pre);
  alignment_frame_ = best;
  if (options.transfer_motion) calibrate_transfer(options.transfer);
}

void Retargeter::calibrate_transfer(const MotionTransferOptions& options) {
  MarkerSample calib;
  std::vector<MarkerSample> samples;
  auto sample = [&](std::int64_t k) {
    MarkerFrame f;
    gaps_.stream().read(k, f);
    MarkerSample s;
    for (std::size_t m : marker_of_) {
      s.positions.push_back(transform_.apply(f.positions[m].cast<double>()).cast<float>());
      s.valid.push_back(f.valid[m]);
    }
    return s;
  };
  calib = sample(alignment_frame_);
  const std::int64_t n = frame_count();
  const std::int64_t count = std::min<std::int64_t>(std::max(1, options.samples), n);
  for (std::int64_t s = 0; s < count; ++s) samples.push_back(sample(count == 1 ? 0 : s * (n - 1) / (count - 1)));
  std::vector<Vec3f> rest;
  for (const MarkerAnchor& b : bindings_) rest.push_back(b.rest);
  transfer_ = std::make_unique<MotionTransfer>(rest, calib, samples, options);
}

void Retargeter::read(std::int64_t frame, RetargetFrame& out) {
  gaps_.read(frame, frame_, &filled_);
  out.time = frame_.time;
  out.targets.resize(bindings_.size());
  out.valid.resize(bindings_.size());
  out.filled.resize(bindings_.size());
  for (std::size_t b = 0; b < bindings_.size(); ++b) {
    const std::size_t m = marker_of_[b];
    out.targets[b] = transform_.apply(frame_.positions[m].cast<double>()).cast<float>();
    out.valid[b] = frame_.valid[m];
    out.filled[b] = filled_[m];
  }
  if (transfer_) transfer_->apply(out.targets, out.valid);
}

std::vector<MarkerAnchor> bind_to_skin(BvhMarkerStream& stream, std::vector<MarkerAnchor> bindings,
                                        const RetargetOptions& options, double max_offset_fraction) {
  std::vector<MarkerAnchor> joints;
  for (const MarkerAnchor& b : bindings)
    if (stream.has_joint(b.label)) joints.push_back(b);
  if (joints.size() < 3) return bindings;
  Similarity to_model;
  std::int64_t frame = -1;
  {
    Retargeter fit(stream, joints, options);
    frame = fit.alignment_frame();
    to_model = fit.transform();
  }
  if (frame < 0) return bindings;
  const Similarity to_file = to_model.inverse();
  const Vec3d up = options.model_up.vector();
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const MarkerAnchor& b : bindings) {
    const double h = b.rest.cast<double>().dot(up);
    lo = std::min(lo, h);
    hi = std::max(hi, h);
  }
  const double max_offset = max_offset_fraction * (hi - lo);
  const MarkerFrame f = stream.read(frame);
  const auto& labels = stream.labels();
  for (MarkerAnchor& b : bindings) {
    if (!stream.has_joint(b.label)) continue;
    const auto at = std::size_t(std::find(labels.begin(), labels.end(), b.label) - labels.begin());
    if ((to_model.apply(f.positions[at].cast<double>()) - b.rest.cast<double>()).norm() > max_offset) continue;
    const std::string label = b.label + "@skin";
    stream.add_skin_point_at_frame(b.label, to_file.apply(b.rest.cast<double>()), frame, label);
    b.label = label;
  }
  return bindings;
}

}  // namespace boneless::mocap
