// C3D writer: for tests (generated files in every processor / storage format, long clips above
// 65535 frames, more than 255 points) and for exporting retargeted markers. Streams frames
// from a callback, so a long clip never sits in memory; the file appears atomically.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "mocap_io/c3d_reader.h"

namespace boneless::mocap {

// How frame counts above 65535 are stated (the header then holds 65535).
enum class C3dLongFrames { kActualFields, kPointFramesFloat, kLongFrames };

struct C3dWriteSpec {
  C3dProcessor processor = C3dProcessor::kIntel;
  C3dStorage storage = C3dStorage::kFloat;
  double scale = 0.1;              // integer storage: coordinate step; also the residual step
  double rate = 100.0;
  std::int64_t first_frame = 1;
  std::vector<std::string> labels; // one per point; the point count
  std::string units = "mm";
  std::uint32_t analog_channels = 0;
  std::uint32_t analog_samples_per_frame = 0;  // per channel
  std::vector<std::string> analog_labels;
  std::vector<double> analog_scale, analog_offset;  // per channel (empty: 1 and 0)
  double analog_gen_scale = 1.0;
  std::vector<C3dEvent> events;    // from_header ones go to the header (max 18), others to EVENT
  C3dLongFrames long_frames = C3dLongFrames::kActualFields;
  // Quirks real files show, to exercise the reader: parameter block number (>= 2), header
  // DATA_START left 0 (only POINT:DATA_START states it), locked (negative-length) names and an
  // extra parameter with an empty name.
  int parameter_block = 2;
  bool header_data_start_zero = false;
  bool locked_names = false;
  bool empty_parameter_name = false;
  bool write_units = true, write_rate_parameter = true;
};

// Fills frame k (0-based) of the clip: xyz (labels.size() entries), valid, residual (may be
// left empty: 0), camera_mask (may be empty), analog_raw (channels x samples per frame,
// interleaved [sample][channel]; may be empty: 0).
using C3dFrameSource = std::function<void(std::int64_t, C3dFrame&)>;

// Writes `frames` frames to `path` atomically (the old file is untouched on error).
// Throws InputError for specs that C3D cannot hold (more than 65535 points, labels > 255 chars).
void write_c3d(const std::filesystem::path& path, const C3dWriteSpec& spec, std::int64_t frames, const C3dFrameSource& fill);

// Same, into memory (tests, fuzz corpora).
std::vector<std::uint8_t> write_c3d_bytes(const C3dWriteSpec& spec, std::int64_t frames, const C3dFrameSource& fill);

}  // namespace boneless::mocap
