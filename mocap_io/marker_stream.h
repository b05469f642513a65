// One interface over C3D and BVH marker data: labels, rate, units, frame count and random
// access to frames. Implementations read on demand (memory does not grow with clip length).
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/types.h"

namespace boneless::mocap {

struct MarkerFrame {
  double time = 0.0;                // seconds from the first readable frame
  std::vector<Vec3f> positions;     // one per label, in the stream's units
  std::vector<std::uint8_t> valid;  // 1 where the position was measured
};

class MarkerStream {
 public:
  virtual ~MarkerStream() = default;
  // Marker names, one per position of a frame (never changes after opening).
  virtual const std::vector<std::string>& labels() const = 0;
  // Frames per second; 0 when the file states none.
  virtual double rate() const = 0;
  // Length unit of the positions ("mm", "m", ...); "" when the file states none.
  virtual const std::string& units() const = 0;
  // Frames that can be read.
  virtual std::int64_t frame_count() const = 0;
  // Reads frame `frame` (0-based) into `out`, reusing its storage. Throws InputError (naming the
  // file and frame) for an out-of-range index or an unreadable frame.
  virtual void read(std::int64_t frame, MarkerFrame& out) = 0;

  MarkerFrame read(std::int64_t frame) {
    MarkerFrame f;
    read(frame, f);
    return f;
  }
  std::size_t marker_count() const { return labels().size(); }
};

// Opens a .c3d or .bvh file (by extension, case-insensitive) as a marker stream.
// Throws InputError for other extensions or unreadable files.
std::unique_ptr<MarkerStream> open_marker_stream(const std::filesystem::path& path);

}  // namespace boneless::mocap
