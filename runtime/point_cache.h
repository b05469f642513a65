// PC2 point caches (the format Blender, 3ds Max and Houdini read): little-endian
//   char[12] "POINTCACHE2\0", int32 version (1), int32 point count, float start frame,
//   float sample rate, int32 sample count, then sample count * point count * float32 xyz.
// The writer streams frames to a temporary file beside the target, rewrites the header with
// the final sample count at close() and renames it over the target: a failed or abandoned
// export never leaves a partial .pc2.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <span>
#include <vector>

#include "core/types.h"

namespace boneless::runtime {

struct Pc2Header {
  std::uint32_t point_count = 0;
  float start_frame = 0;
  float sample_rate = 1;  // frames between samples (1 = every frame)
  std::uint32_t sample_count = 0;
};

class Pc2Writer {
 public:
  // Opens the temporary file. Throws InputError naming `path` if it cannot be created or
  // point_count is 0.
  Pc2Writer(std::filesystem::path path, std::uint32_t point_count, float start_frame = 0, float sample_rate = 1);
  // Without close(): the temporary is removed and `path` is untouched.
  ~Pc2Writer();
  Pc2Writer(const Pc2Writer&) = delete;
  Pc2Writer& operator=(const Pc2Writer&) = delete;

  // Appends one sample. Throws std::invalid_argument on a wrong point count, InputError on I/O.
  void write_frame(std::span<const Vec3f> points);
  // Rewrites the header with the sample count, flushes and renames. Throws InputError on I/O.
  void close();
  std::uint32_t frame_count() const { return samples_; }

 private:
  std::filesystem::path path_, temp_;
  std::ofstream out_;
  std::uint32_t points_, samples_ = 0;
  bool closed_ = false;
  std::vector<char> buffer_;
};

// Random access reader. Throws InputError naming the file and byte offset for a wrong magic,
// version, a zero point count, or a file shorter than its header says.
class Pc2Reader {
 public:
  explicit Pc2Reader(const std::filesystem::path& path);
  const Pc2Header& header() const { return header_; }
  // Sample `index` (< sample_count).
  std::vector<Vec3f> read_frame(std::uint32_t index);

 private:
  std::filesystem::path path_;
  std::ifstream in_;
  Pc2Header header_;
};

struct PointCache {
  Pc2Header header;
  std::vector<std::vector<Vec3f>> frames;
};

// The whole file (see Pc2Reader for errors).
PointCache read_pc2(const std::filesystem::path& path);

}  // namespace boneless::runtime
