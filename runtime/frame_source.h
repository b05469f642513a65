// What the player plays: any source of per-frame vertex positions (the CLI wires the mocap
// stream + decoder; tests use a synthetic source). The runtime knows nothing of solvers or
// mocap formats.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "core/types.h"

namespace boneless::runtime {

struct SourceFrame {
  std::vector<Vec3f> positions;  // one per mesh vertex
  std::vector<Vec3f> markers;    // marker targets to draw (may be empty)
  // Extra per-frame timings the source measured itself, e.g. {"stream", 0.3}, {"decode", 4.1}.
  std::vector<std::pair<std::string, double>> timings_ms;
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  virtual std::size_t frame_count() const = 0;
  // Frames per second of the clip (> 0).
  virtual double frame_rate() const = 0;
  // Fills `out` with frame `index` (< frame_count()); `out` is reused between calls, so its
  // vectors keep their capacity. Called from the player's worker thread, one call at a time.
  // May throw; the player rethrows on the main thread.
  virtual void produce(std::size_t index, SourceFrame& out) = 0;
  // Box containing every frame, for the camera and ground; empty if unknown (the player then
  // uses the first frame's box).
  virtual BoundingBox bounds() const { return {}; }
  // The source's own name for frame `index` when it differs from the index (a clip played from
  // its frame 450 on: "clip frame 450"), for captions; empty otherwise. Thread-safe.
  virtual std::string frame_label(std::size_t) const { return {}; }
};

}  // namespace boneless::runtime
