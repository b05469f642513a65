// A procedural FrameSource for tests, benchmarks and smoke runs: a mesh (e.g. a capsule from
// assets/shapes.h) bending and twisting like a waving arm, with markers riding on chosen vertices.
#pragma once

#include "core/mesh.h"
#include "runtime/frame_source.h"

namespace boneless::runtime {

class WavingSource final : public FrameSource {
 public:
  // `rest` is deformed about the y axis from its lowest to highest point; `frames` frames at
  // `fps`; one marker per `marker_stride`-th vertex (0 = no markers).
  WavingSource(Mesh rest, std::size_t frames, double fps, std::size_t marker_stride = 0);

  std::size_t frame_count() const override { return frames_; }
  double frame_rate() const override { return fps_; }
  void produce(std::size_t index, SourceFrame& out) override;
  BoundingBox bounds() const override { return bounds_; }
  const Mesh& rest() const { return rest_; }

  // The positions of frame `index` (what produce() writes), for checks.
  std::vector<Vec3f> positions(std::size_t index) const;

 private:
  void fill(std::size_t index, SourceFrame& out) const;

  Mesh rest_;
  std::size_t frames_;
  double fps_;
  std::size_t marker_stride_;
  float y0_ = 0, height_ = 1;
  BoundingBox bounds_;
};

}  // namespace boneless::runtime
