// Where rendered frames go for `boneless render`: a video (.mp4/.mkv/.mov through ffmpeg) or a
// numbered image sequence ("out_%05d.png"). Both are all-or-nothing per file: a video appears
// only at close(), each PNG is written atomically.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "runtime/image.h"

namespace boneless::runtime {

class FrameOutput {
 public:
  virtual ~FrameOutput() = default;
  // Writes the frame with clip index `frame` (used in image-sequence names).
  virtual void write(std::size_t frame, const RgbaImage& image) = 0;
  // Finishes (renames the video into place). Without it a video is discarded.
  virtual void close() = 0;
};

// Expands the single printf-style "%d" / "%0Nd" in `pattern` with `frame`. Throws InputError
// naming the pattern when it has none, more than one, or another % conversion ("%%" is a %).
std::string expand_frame_pattern(const std::string& pattern, std::size_t frame);

// A video for .mp4/.mkv/.mov (see VideoWriter for its errors), else an image sequence, which
// needs a frame number pattern and a .png extension (InputError otherwise).
std::unique_ptr<FrameOutput> open_frame_output(const std::filesystem::path& path, std::uint32_t width,
                                               std::uint32_t height, double fps);

}  // namespace boneless::runtime
