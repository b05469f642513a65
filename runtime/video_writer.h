// Video files through the `ffmpeg` program: raw RGBA frames are piped to its stdin and encoded
// with libx264 (yuv420p, given fps). ffmpeg writes a temporary file beside the target, renamed
// over it by close(); an abandoned or failed encode leaves the target untouched.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <filesystem>
#include <string>

#include "runtime/image.h"

namespace boneless::runtime {

// Path of the ffmpeg executable ($BONELESS_FFMPEG, else `ffmpeg` on $PATH), or empty.
std::filesystem::path find_ffmpeg();

class VideoWriter {
 public:
  // Starts ffmpeg for a width x height video at `fps` frames per second. The container follows
  // the extension (.mp4, .mkv, .mov). Width and height must be even (yuv420p).
  // Throws std::runtime_error naming the fix when ffmpeg is missing (apt-get install ffmpeg),
  // InputError for an unsupported extension, odd size or a bad fps.
  VideoWriter(std::filesystem::path path, std::uint32_t width, std::uint32_t height, double fps, int crf = 18);
  // Without close(): ffmpeg is stopped and the temporary removed.
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // Sends one frame (must be width x height). Throws InputError if ffmpeg died (with its
  // last error line).
  void write_frame(const RgbaImage& frame);
  // Closes the pipe, waits for ffmpeg, renames the file. Throws InputError if ffmpeg failed.
  void close();
  std::uint64_t frame_count() const { return frames_; }

 private:
  std::string ffmpeg_log_tail() const;
  void abort();

  std::filesystem::path path_, temp_, log_;
  std::uint32_t width_, height_;
  pid_t pid_ = -1;
  int pipe_ = -1;
  std::uint64_t frames_ = 0;
  bool closed_ = false;
};

}  // namespace boneless::runtime
