// BVH (Biovision hierarchy) reader. Opening parses the HIERARCHY and indexes the byte offset of
// every MOTION row (8 bytes per frame plus a line number); rows are parsed on demand, so a long
// clip costs a few bytes per frame, not its values.
//
// Accepted: channel order and rotation order per joint (files mix ZYX and ZXY), position
// channels on any joint, End Sites, several ROOTs, names with spaces or ':', numbers in
// scientific notation, CRLF or LF line ends, tabs. A header "Frames:" count that disagrees with
// the rows present: the rows win (warning). A last row cut short (truncated file) is dropped
// with a warning, so a truncated file reads as its complete rows (a last row that keeps its
// value count but was cut inside its last number reads that number short); a short or long row
// elsewhere, a missing token or a non-number is an InputError naming the line.
//
// Joint transforms (see bvh_kinematics.h): local = T(OFFSET + position channels) * R, where R is
// the product of the rotation channels in the order listed (degrees). A ROOT's OFFSET is
// treated like any joint's: it is added to the root's position channels (a root with a
// non-zero OFFSET and position channels sits at OFFSET + position; without position channels
// at OFFSET). Nothing is re-centred.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/types.h"
#include "mocap_io/byte_source.h"

namespace boneless::mocap {

enum class BvhChannel : std::uint8_t { kXposition, kYposition, kZposition, kXrotation, kYrotation, kZrotation };

const char* to_string(BvhChannel c);

struct BvhJoint {
  std::string name;           // "" for End Sites
  int parent = -1;            // index into joints, -1 for a ROOT
  bool end_site = false;
  Vec3d offset = Vec3d::Zero();
  std::vector<BvhChannel> channels;
  int first_channel = 0;      // index of this joint's first value in a motion row
  std::int64_t line = 0;      // line of its ROOT / JOINT / End Site keyword
};

struct BvhInfo {
  std::vector<BvhJoint> joints;   // ROOT, JOINTs and End Sites in file order (parents first)
  std::size_t channel_count = 0;  // values per motion row
  std::int64_t stated_frames = 0; // the "Frames:" line
  std::int64_t frames = 0;        // rows that can be read
  double frame_time = 0.0;        // seconds ("Frame Time:")
  std::vector<std::string> warnings;
  // Indices of the joints that are not End Sites, in file order.
  std::vector<int> joint_indices() const;
};

class BvhReader {
 public:
  // Throws InputError (file, line, reason) when the hierarchy or the MOTION header is malformed.
  explicit BvhReader(const std::filesystem::path& path);
  explicit BvhReader(std::unique_ptr<ByteSource> source);
  ~BvhReader();
  BvhReader(BvhReader&&) noexcept;
  BvhReader& operator=(BvhReader&&) noexcept;

  const BvhInfo& info() const { return info_; }
  const std::string& name() const;

  // Parses row `frame` (0-based, < info().frames) into `values` (channel_count entries).
  // Throws InputError naming the line and frame for a non-number or a wrong value count.
  void read_channels(std::int64_t frame, std::vector<double>& values);

  // Line number (1-based) of row `frame`.
  std::int64_t line_of(std::int64_t frame) const;

 private:
  void parse();

  std::unique_ptr<ByteSource> src_;
  BvhInfo info_;
  std::vector<std::uint64_t> row_offset_;  // frames + 1 entries (end of the last row last)
  std::vector<std::uint32_t> row_line_;
  std::string row_buf_;
};

}  // namespace boneless::mocap
