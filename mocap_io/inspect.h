// What is in a motion file: the summary behind `boneless inspect FILE.c3d|FILE.bvh`.
// JSON field names (fixed by issue 4): format, points, labels, rate, first_frame, frames, units,
// analog_channels, analog_rate, events, joints, frame_time, data; plus vendor, processor,
// storage, scale, analog_labels, gaps, warnings. `data` holds frames A..B of the --frames
// range (0-based, A inclusive, B exclusive): C3D {"index": k, "xyz": [[x, y, z] | null, ...]}
// in file units, BVH {"index": k, "world": [[x, y, z] per joint]} (joint world positions in
// file units, End Sites excluded). Without a range `data` is empty. BVH states no first frame
// or units: first_frame and units are null; C3D has no joints: joints is null.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace boneless::mocap {

struct FrameRange {
  std::int64_t begin = 0, end = 0;  // [begin, end)
};

// Parses "A:B", "A:" (to the end) or ":B" against a clip of `frames` frames; "" is the empty
// range. Throws InputError naming `file` when the text is malformed or outside 0..frames.
FrameRange parse_frame_range(const std::string& text, std::int64_t frames, const std::string& file);

// True for .c3d and .bvh (case-insensitive).
bool is_motion_file(const std::filesystem::path& path);

// The summary as JSON. Throws InputError for unreadable files or a bad range.
nlohmann::json inspect_json(const std::filesystem::path& file, const std::string& frames = "");

// The readable summary (several lines, ending in a newline); frames of the range are listed.
std::string inspect_text(const std::filesystem::path& file, const std::string& frames = "");

}  // namespace boneless::mocap
