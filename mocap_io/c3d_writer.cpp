// C3D writer (format: "The C3D File Format User Guide", c3d.org). Layout written: header block
// 1, parameter section at spec.parameter_block, data right after the parameters.
#include "mocap_io/c3d_writer.h"

#include <algorithm>
#include <cmath>
#include <ostream>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "mocap_io/c3d_decode.h"

namespace boneless::mocap {
namespace {

using c3d::put_f32;
using c3d::put_u16;

struct ParamBuilder {
  C3dProcessor proc;
  bool locked;
  std::vector<std::uint8_t> out;
  int group_id = 0;

  void record(const std::string& name, int id, const std::vector<std::uint8_t>& body) {
    const auto n = static_cast<std::int8_t>(name.size());
    out.push_back(static_cast<std::uint8_t>(locked ? -n : n));
    out.push_back(static_cast<std::uint8_t>(static_cast<std::int8_t>(id)));
    out.insert(out.end(), name.begin(), name.end());
    std::uint8_t off[2];
    put_u16(static_cast<std::uint16_t>(body.size() + 2), off, proc);
    out.push_back(off[0]);
    out.push_back(off[1]);
    out.insert(out.end(), body.begin(), body.end());
  }
  void group(const std::string& name, int id) {
    group_id = id;
    record(name, -id, {0});
  }
  std::vector<std::uint8_t> head(int type, const std::vector<int>& dims) {
    std::vector<std::uint8_t> b;
    b.push_back(static_cast<std::uint8_t>(static_cast<std::int8_t>(type)));
    b.push_back(static_cast<std::uint8_t>(dims.size()));
    for (int d : dims) b.push_back(static_cast<std::uint8_t>(d));
    return b;
  }
  void ints(const std::string& name, const std::vector<int>& values, bool scalar = false) {
    auto b = head(2, scalar ? std::vector<int>{} : std::vector<int>{static_cast<int>(values.size())});
    for (int v : values) {
      std::uint8_t w[2];
      put_u16(static_cast<std::uint16_t>(v), w, proc);
      b.push_back(w[0]);
      b.push_back(w[1]);
    }
    b.push_back(0);
    record(name, group_id, b);
  }
  void floats(const std::string& name, const std::vector<float>& values, std::vector<int> dims = {}) {
    if (dims.empty() && values.size() != 1) dims = {static_cast<int>(values.size())};
    auto b = head(4, dims);
    for (float v : values) {
      std::uint8_t w[4];
      put_f32(v, w, proc);
      b.insert(b.end(), w, w + 4);
    }
    b.push_back(0);
    record(name, group_id, b);
  }
  void strings(const std::string& name, const std::vector<std::string>& values) {
    std::size_t len = 1;
    for (const auto& s : values) len = std::max(len, s.size());
    auto b = head(-1, {static_cast<int>(len), static_cast<int>(values.size())});
    for (const auto& s : values) {
      b.insert(b.end(), s.begin(), s.end());
      b.insert(b.end(), len - s.size(), ' ');
    }
    b.push_back(0);
    record(name, group_id, b);
  }
  void text(const std::string& name, const std::string& value) {
    auto b = head(-1, {static_cast<int>(value.size())});
    b.insert(b.end(), value.begin(), value.end());
    b.push_back(0);
    record(name, group_id, b);
  }
  // Arrays above 255 entries continue in NAME2, NAME3...
  void string_array(const std::string& name, const std::vector<std::string>& values) {
    for (std::size_t at = 0, k = 1; at < values.size() || k == 1; at += 255, ++k) {
      const auto end = std::min(values.size(), at + 255);
      strings(k == 1 ? name : name + std::to_string(k), std::vector<std::string>(values.begin() + static_cast<std::ptrdiff_t>(at),
                                                                                values.begin() + static_cast<std::ptrdiff_t>(end)));
      if (end >= values.size()) break;
    }
  }
};

void write_stream(std::ostream& os, const C3dWriteSpec& s, std::int64_t frames, const C3dFrameSource& fill, const std::string& name) {
  const std::size_t points = s.labels.size();
  if (points > 65535) throw InputError(name, "", "C3D holds at most 65535 points");
  if (s.parameter_block < 2 || s.parameter_block > 200) throw InputError(name, "", "parameter block must be 2..200");
  if (frames < 0 || frames > 0xffffffffll) throw InputError(name, "", "frame count out of range");
  for (const auto& l : s.labels)
    if (l.size() > 255) throw InputError(name, "", "label longer than 255 characters");
  const C3dProcessor P = s.processor;
  const bool is_float = s.storage == C3dStorage::kFloat;
  const std::uint32_t analog_words = s.analog_channels * s.analog_samples_per_frame;
  if (analog_words > 65535) throw InputError(name, "", "too many analog samples per frame");
  const std::int64_t last = s.first_frame + frames - 1;
  const bool is_long = last > 65535 || frames > 65535;

  // Parameters; DATA_START is patched once the section's size is known.
  ParamBuilder pb{P, s.locked_names, {}};
  pb.group("POINT", 1);
  pb.ints("USED", {static_cast<int>(points)}, true);
  pb.floats("SCALE", {static_cast<float>(is_float ? -s.scale : s.scale)});
  if (s.write_rate_parameter) pb.floats("RATE", {static_cast<float>(s.rate)});
  const std::size_t ds_at = pb.out.size() + 2 + 10 + 2 + 2;  // data of DATA_START (name "DATA_START")
  pb.ints("DATA_START", {0}, true);
  if (is_long && s.long_frames == C3dLongFrames::kPointFramesFloat) pb.floats("FRAMES", {static_cast<float>(frames)});
  else pb.ints("FRAMES", {static_cast<int>(std::min<std::int64_t>(frames, 65535))}, true);
  if (is_long && s.long_frames == C3dLongFrames::kLongFrames) pb.floats("LONG_FRAMES", {static_cast<float>(frames)});
  if (s.write_units) pb.text("UNITS", s.units);
  pb.string_array("LABELS", s.labels);
  pb.group("ANALOG", 2);
  pb.ints("USED", {static_cast<int>(s.analog_channels)}, true);
  if (s.analog_channels > 0) {
    pb.floats("RATE", {static_cast<float>(s.rate * s.analog_samples_per_frame)});
    pb.floats("GEN_SCALE", {static_cast<float>(s.analog_gen_scale)});
    std::vector<float> sc(s.analog_channels, 1.0f);
    std::vector<int> of(s.analog_channels, 0);
    for (std::size_t c = 0; c < s.analog_channels; ++c) {
      if (c < s.analog_scale.size()) sc[c] = static_cast<float>(s.analog_scale[c]);
      if (c < s.analog_offset.size()) of[c] = static_cast<int>(std::lround(s.analog_offset[c]));
    }
    pb.floats("SCALE", sc, {static_cast<int>(sc.size())});
    pb.ints("OFFSET", of);
    std::vector<std::string> al = s.analog_labels;
    al.resize(s.analog_channels);
    for (std::size_t c = 0; c < al.size(); ++c)
      if (al[c].empty()) al[c] = "A" + std::to_string(c + 1);
    pb.string_array("LABELS", al);
  }
  pb.group("TRIAL", 3);
  if (is_long && s.long_frames == C3dLongFrames::kActualFields) {
    const auto f = static_cast<std::uint32_t>(s.first_frame), l = static_cast<std::uint32_t>(last);
    pb.ints("ACTUAL_START_FIELD", {static_cast<int>(f & 0xffff), static_cast<int>(f >> 16)});
    pb.ints("ACTUAL_END_FIELD", {static_cast<int>(l & 0xffff), static_cast<int>(l >> 16)});
  }
  std::vector<C3dEvent> header_events, group_events;
  for (const auto& e : s.events) (e.from_header && header_events.size() < 18 ? header_events : group_events).push_back(e);
  if (!group_events.empty()) {
    pb.group("EVENT", 4);
    pb.ints("USED", {static_cast<int>(group_events.size())}, true);
    std::vector<float> times;
    std::vector<std::string> labels, contexts;
    for (const auto& e : group_events) {
      const double minutes = std::floor(e.time / 60.0);
      times.push_back(static_cast<float>(minutes));
      times.push_back(static_cast<float>(e.time - 60.0 * minutes));
      labels.push_back(e.label);
      contexts.push_back(e.context);
    }
    pb.floats("TIMES", times, {2, static_cast<int>(group_events.size())});
    pb.string_array("LABELS", labels);
    pb.string_array("CONTEXTS", contexts);
  }
  if (s.empty_parameter_name) {
    pb.group("", 5);
    pb.ints("", {7}, true);
  }
  // Last record: offset 0 ends the chain.
  {
    // Rewrite the final record's offset to 0 by walking the chain.
    std::size_t pos = 0, last_off = 0;
    while (pos < pb.out.size()) {
      const std::size_t n = static_cast<std::size_t>(std::abs(static_cast<std::int8_t>(pb.out[pos])));
      last_off = pos + 2 + n;
      const std::size_t off = c3d::u16(&pb.out[last_off], P);
      pos = last_off + off;
    }
    pb.out[last_off] = 0;
    pb.out[last_off + 1] = 0;
  }
  std::vector<std::uint8_t> section(4, 0);
  section.insert(section.end(), pb.out.begin(), pb.out.end());
  const std::size_t blocks = (section.size() + 511) / 512;
  if (blocks > 255) throw InputError(name, "", "parameter section too large for C3D (more than 255 blocks)");
  section.resize(blocks * 512, 0);
  section[0] = 1;
  section[1] = 0x50;
  section[2] = static_cast<std::uint8_t>(blocks);
  section[3] = static_cast<std::uint8_t>(83 + (P == C3dProcessor::kIntel ? 1 : P == C3dProcessor::kDec ? 2 : 3));
  const std::uint32_t data_block = static_cast<std::uint32_t>(s.parameter_block) + static_cast<std::uint32_t>(blocks);
  if (data_block > 65535) throw InputError(name, "", "data start beyond 65535 blocks");
  put_u16(static_cast<std::uint16_t>(data_block), &section[4 + ds_at], P);

  std::vector<std::uint8_t> h(512, 0);
  h[0] = static_cast<std::uint8_t>(s.parameter_block);
  h[1] = 0x50;
  put_u16(static_cast<std::uint16_t>(points), &h[2], P);
  put_u16(static_cast<std::uint16_t>(analog_words), &h[4], P);
  put_u16(static_cast<std::uint16_t>(std::min<std::int64_t>(s.first_frame, 65535)), &h[6], P);
  put_u16(static_cast<std::uint16_t>(std::min<std::int64_t>(last, 65535)), &h[8], P);
  put_u16(10, &h[10], P);
  put_f32(static_cast<float>(is_float ? -s.scale : s.scale), &h[12], P);
  put_u16(static_cast<std::uint16_t>(s.header_data_start_zero ? 0 : data_block), &h[16], P);
  put_u16(static_cast<std::uint16_t>(s.analog_samples_per_frame), &h[18], P);
  put_f32(static_cast<float>(s.rate), &h[20], P);
  if (!header_events.empty()) {
    put_u16(12345, &h[298], P);
    put_u16(static_cast<std::uint16_t>(header_events.size()), &h[300], P);
    for (std::size_t i = 0; i < header_events.size(); ++i) {
      put_f32(static_cast<float>(header_events[i].time), &h[304 + 4 * i], P);
      h[376 + i] = 1;
      std::string l = header_events[i].label;
      l.resize(4, ' ');
      std::copy(l.begin(), l.end(), h.begin() + static_cast<std::ptrdiff_t>(396 + 4 * i));
    }
  }
  os.write(reinterpret_cast<const char*>(h.data()), 512);
  const std::vector<char> gap(static_cast<std::size_t>(s.parameter_block - 2) * 512, 0);
  os.write(gap.data(), static_cast<std::streamsize>(gap.size()));
  os.write(reinterpret_cast<const char*>(section.data()), static_cast<std::streamsize>(section.size()));

  const std::size_t word = is_float ? 4 : 2;
  std::vector<std::uint8_t> buf((points * 4 + analog_words) * word);
  C3dFrame f;
  const double inv = 1.0 / s.scale;
  for (std::int64_t k = 0; k < frames; ++k) {
    f.xyz.assign(points, Vec3f::Zero());
    f.valid.assign(points, 1);
    f.residual.clear();
    f.camera_mask.clear();
    f.analog_raw.clear();
    fill(k, f);
    BONELESS_ASSERT(f.xyz.size() == points && f.valid.size() == points, "frame source changed the point count");
    std::uint8_t* b = buf.data();
    for (std::size_t i = 0; i < points; ++i) {
      const bool ok = f.valid[i] != 0;
      const double r = i < f.residual.size() ? f.residual[i] : 0.0;
      const int cam = i < f.camera_mask.size() ? f.camera_mask[i] : 0;
      const int resid_word = ok ? (cam << 8) | static_cast<int>(std::clamp<long>(std::lround(r * inv), 0, 255)) : -1;
      if (is_float) {
        for (int c = 0; c < 3; ++c) put_f32(ok ? f.xyz[i][c] : 0.0f, b + 4 * c, P);
        put_f32(static_cast<float>(resid_word), b + 12, P);
        b += 16;
      } else {
        for (int c = 0; c < 3; ++c) {
          const long q = ok ? std::clamp<long>(std::lround(f.xyz[i][c] * inv), -32768, 32767) : 0;
          put_u16(static_cast<std::uint16_t>(static_cast<std::int16_t>(q)), b + 2 * c, P);
        }
        put_u16(static_cast<std::uint16_t>(static_cast<std::int16_t>(resid_word)), b + 6, P);
        b += 8;
      }
    }
    for (std::size_t a = 0; a < analog_words; ++a) {
      const float v = a < f.analog_raw.size() ? f.analog_raw[a] : 0.0f;
      if (is_float) {
        put_f32(v, b, P);
        b += 4;
      } else {
        put_u16(static_cast<std::uint16_t>(static_cast<std::int16_t>(std::clamp<long>(std::lround(v), -32768, 32767))), b, P);
        b += 2;
      }
    }
    os.write(reinterpret_cast<const char*>(buf.data()), static_cast<std::streamsize>(buf.size()));
  }
  // Pad to a whole block, as most writers do.
  const std::uint64_t data_bytes = static_cast<std::uint64_t>(frames) * buf.size();
  const std::vector<char> pad(static_cast<std::size_t>((512 - data_bytes % 512) % 512), 0);
  os.write(pad.data(), static_cast<std::streamsize>(pad.size()));
}

}  // namespace

void write_c3d(const std::filesystem::path& path, const C3dWriteSpec& spec, std::int64_t frames, const C3dFrameSource& fill) {
  write_file_atomically(path, [&](std::ostream& os) { write_stream(os, spec, frames, fill, path.string()); });
}

std::vector<std::uint8_t> write_c3d_bytes(const C3dWriteSpec& spec, std::int64_t frames, const C3dFrameSource& fill) {
  std::ostringstream os(std::ios::binary);
  write_stream(os, spec, frames, fill, "<memory>");
  const std::string s = os.str();
  return {s.begin(), s.end()};
}

}  // namespace boneless::mocap
