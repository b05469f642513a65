// C3D reader (https://www.c3d.org, "The C3D File Format User Guide").
//
// Opening reads the 512-byte header and the parameter section only; frames are read on demand
// (read_frame seeks to the frame), so memory does not grow with the clip's length.
//
// Handled: Intel / DEC / MIPS processor formats (DEC floats are VAX F-floats: word-swapped IEEE
// with exponent bias 129, i.e. IEEE / 4), integer storage (values x POINT:SCALE) and float
// storage, DATA_START found only in POINT:DATA_START, header pointers that move the parameter
// block, frame counts above 65535 (POINT:FRAMES as float, TRIAL:ACTUAL_START_FIELD /
// ACTUAL_END_FIELD, POINT:LONG_FRAMES), more than 255 points (POINT:LABELS2, LABELS3, ...),
// missing POINT:UNITS / POINT:RATE / ANALOG groups (header values are used), empty and locked
// (negative name length) parameter names, residual word < 0 = invalid sample, analog samples
// interleaved per frame, events from the header and from the EVENT group.
//
// Damaged parameter sections: parsing stops at the first record that points outside the
// section or backwards; what was read is kept, a warning is added to info().warnings, and the
// header supplies whatever is missing. The number of readable frames is the stated count
// capped by the bytes in the file (a truncated file reads as its complete frames, with a
// warning); a file with no readable frame at all is an InputError.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/types.h"
#include "mocap_io/byte_source.h"

namespace boneless::mocap {

enum class C3dProcessor { kIntel, kDec, kMips };
enum class C3dStorage { kInteger, kFloat };

const char* to_string(C3dProcessor p);
const char* to_string(C3dStorage s);

// One parameter record. Numbers are decoded to double whatever their storage; char data is
// kept as bytes. dims are as stored (dims[0] is the string length for char arrays).
struct C3dParameter {
  std::string group;  // upper-cased group name ("" when the group record is missing)
  std::string name;   // upper-cased parameter name (may be empty)
  std::string description;
  int type = 0;       // -1 char, 1 byte, 2 int16, 4 float
  bool locked = false;
  std::vector<int> dims;
  std::vector<double> numbers;     // types 1, 2, 4: one entry per element
  std::vector<std::uint8_t> chars; // type -1

  std::size_t element_count() const;
  // Element i as a number (0 when out of range). For int16 and byte, `as_unsigned` reads
  // the bits as unsigned (DATA_START above 32767 blocks, counts above 32767).
  double number(std::size_t i = 0, bool as_unsigned = false) const;
  // Char data split into strings of dims[0] characters, trailing blanks and NULs removed.
  // A 1-D char parameter yields one string.
  std::vector<std::string> strings() const;
};

struct C3dGroup {
  int id = 0;
  std::string name, description;
  bool locked = false;
};

struct C3dEvent {
  std::string label;
  std::string context;   // EVENT:CONTEXTS ("" for header events)
  double time = 0.0;     // seconds
  bool from_header = false;
};

struct C3dAnalogChannel {
  std::string label, units;
  double scale = 1.0;   // ANALOG:SCALE[i] (1 when missing)
  double offset = 0.0;  // ANALOG:OFFSET[i] (0 when missing)
};

struct C3dInfo {
  C3dProcessor processor = C3dProcessor::kIntel;
  C3dStorage storage = C3dStorage::kFloat;
  std::uint32_t points = 0;
  std::vector<std::string> labels;      // one per point ("" where the file has none)
  std::vector<std::string> descriptions;
  std::string units;                    // POINT:UNITS, "" when missing
  double rate = 0.0;                    // POINT:RATE, else header
  double scale = 1.0;                   // |POINT:SCALE| (integer storage factor; residual factor)
  std::int64_t first_frame = 1;         // as the file states (1-based in most files)
  std::int64_t stated_frames = 0;       // frame count the file states
  std::int64_t frames = 0;              // frames that can actually be read
  std::uint32_t analog_channels = 0;
  std::uint32_t analog_samples_per_frame = 0;  // per channel
  std::uint32_t analog_words_per_frame = 0;    // header word 3: channels x samples per frame
  double analog_rate = 0.0;             // 0 when there are no analog channels
  double analog_gen_scale = 1.0;
  bool analog_unsigned = false;         // ANALOG:FORMAT "UNSIGNED" (integer storage only)
  std::vector<C3dAnalogChannel> analog;
  std::vector<C3dEvent> events;
  std::string manufacturer_company, manufacturer_software;
  int max_interpolation_gap = 0;        // header word 6
  std::uint64_t parameter_start = 0;    // byte offset of the parameter section
  std::uint64_t data_start = 0;         // byte offset of frame 0
  std::uint64_t frame_bytes = 0;        // bytes per frame (points and analog)
  std::vector<std::string> warnings;    // defects worked around while opening
};

// One frame as stored: coordinates in file units (integer storage already multiplied by the
// scale), residual (x scale; -1 when invalid), validity (residual word >= 0), camera mask,
// and raw analog samples, interleaved [sample][channel] (analog_samples_per_frame x channels).
struct C3dFrame {
  std::vector<Vec3f> xyz;
  std::vector<float> residual;
  std::vector<std::uint8_t> valid;
  std::vector<std::uint8_t> camera_mask;
  std::vector<float> analog_raw;
};

class C3dReader {
 public:
  // Opens a file; throws InputError (file, byte, reason) when it is not a readable C3D.
  explicit C3dReader(const std::filesystem::path& path);
  // Reads from any source (fuzzing, tests); same rules.
  explicit C3dReader(std::unique_ptr<ByteSource> source);
  ~C3dReader();
  C3dReader(C3dReader&&) noexcept;
  C3dReader& operator=(C3dReader&&) noexcept;

  const C3dInfo& info() const { return info_; }
  const std::vector<C3dGroup>& groups() const { return groups_; }
  const std::vector<C3dParameter>& parameters() const { return params_; }
  // The parameter GROUP:NAME (case-insensitive), or nullptr.
  const C3dParameter* find(std::string_view group, std::string_view name) const;
  const std::string& name() const;

  // Reads frame `index` (0-based, < info().frames) into `out`, reusing its storage.
  // Throws InputError naming the frame when index is out of range or the bytes cannot be read.
  void read_frame(std::int64_t index, C3dFrame& out);

  // Calibrated analog value of channel `ch` from a raw sample: (raw - offset) * scale * gen_scale.
  double analog_value(std::uint32_t ch, float raw) const;

 private:
  void open();
  void read_header();
  void read_parameters();
  void resolve();

  std::unique_ptr<ByteSource> src_;
  C3dInfo info_;
  std::vector<C3dGroup> groups_;
  std::vector<C3dParameter> params_;
  std::vector<std::uint8_t> header_;
  std::vector<std::uint8_t> frame_buf_;
  // raw header fields
  std::uint32_t h_points_ = 0, h_analog_words_ = 0, h_first_ = 0, h_last_ = 0, h_data_start_ = 0,
                h_analog_per_frame_ = 0;
  float h_scale_ = 0.f, h_rate_ = 0.f;
  int param_block_ = 0;
};

}  // namespace boneless::mocap
