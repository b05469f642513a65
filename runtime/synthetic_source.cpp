// Procedural waving deformation (see synthetic_source.h).
#include "runtime/synthetic_source.h"

#include <chrono>
#include <cmath>

namespace boneless::runtime {

WavingSource::WavingSource(Mesh rest, std::size_t frames, double fps, std::size_t marker_stride)
    : rest_(std::move(rest)), frames_(frames), fps_(fps), marker_stride_(marker_stride) {
  const BoundingBox b = bounding_box(rest_.positions);
  y0_ = b.min.y();
  height_ = std::max(b.extent().y(), 1e-6f);
  // Conservative bounds: the bend keeps points within their distance from the base axis.
  float reach = 0;
  for (const Vec3f& p : rest_.positions) reach = std::max(reach, (p - Vec3f(0, y0_, 0)).norm());
  bounds_.extend(Vec3f(-reach, y0_, -reach));
  bounds_.extend(Vec3f(reach, y0_ + reach, reach));
}

void WavingSource::produce(std::size_t index, SourceFrame& out) { fill(index, out); }

void WavingSource::fill(std::size_t index, SourceFrame& out) const {
  const auto t0 = std::chrono::steady_clock::now();
  const float t = static_cast<float>(index / fps_);
  const float bend = 0.6f * std::sin(2.0f * 3.14159265f * 0.5f * t);
  const float twist = 0.4f * std::sin(2.0f * 3.14159265f * 0.25f * t);
  out.positions.resize(rest_.positions.size());
  for (std::size_t i = 0; i < rest_.positions.size(); ++i) {
    const Vec3f& p = rest_.positions[i];
    const float s = (p.y() - y0_) / height_;  // 0 at the base, 1 at the top
    const float a = bend * s * s, c = twist * s;
    // Twist about y, then bend in the xy plane about the base.
    const float x = p.x() * std::cos(c) - p.z() * std::sin(c);
    const float z = p.x() * std::sin(c) + p.z() * std::cos(c);
    const float y = p.y() - y0_;
    out.positions[i] = Vec3f(x * std::cos(a) - y * std::sin(a), y0_ + x * std::sin(a) + y * std::cos(a), z);
  }
  out.markers.clear();
  if (marker_stride_ > 0)
    for (std::size_t i = 0; i < out.positions.size(); i += marker_stride_) out.markers.push_back(out.positions[i]);
  out.timings_ms.assign(
      {{"deform", std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count()}});
}

std::vector<Vec3f> WavingSource::positions(std::size_t index) const {
  SourceFrame f;
  fill(index, f);
  return f.positions;
}

}  // namespace boneless::runtime
