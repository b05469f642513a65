// QTM RT packets (see qtm_protocol.h for the layout). Every read is bounds-checked: a packet from
// the network is untrusted input.
#include "mocap_io/qtm_protocol.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "core/byte_reader.h"
#include "core/error.h"

namespace boneless::mocap::qtm {
namespace {

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(std::uint8_t(v >> (8 * i)));
}
void put_u16(std::vector<std::uint8_t>& out, std::uint16_t v) {
  out.push_back(std::uint8_t(v));
  out.push_back(std::uint8_t(v >> 8));
}
void put_u64(std::vector<std::uint8_t>& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(std::uint8_t(v >> (8 * i)));
}
void put_f32(std::vector<std::uint8_t>& out, float f) {
  std::uint32_t v;
  std::memcpy(&v, &f, 4);
  put_u32(out, v);
}

std::string xml_escape(std::string_view s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string xml_unescape(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '&') {
      out += s[i];
      continue;
    }
    static constexpr std::pair<std::string_view, char> kEntities[] = {
        {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
    bool matched = false;
    for (auto [name, c] : kEntities) {
      if (s.substr(i, name.size()) == name) {
        out += c;
        i += name.size() - 1;
        matched = true;
        break;
      }
    }
    if (!matched) out += '&';
  }
  return out;
}

// The text between <tag> and </tag> at or after `from` within [from, end); npos when absent.
std::string_view element(std::string_view xml, std::string_view tag, std::size_t from, std::size_t end,
                         std::size_t* after = nullptr) {
  // Appended piecewise: "<" + std::string(tag) trips a false -Wrestrict in GCC 12.
  std::string open(1, '<'), close("</");
  open.append(tag).push_back('>');
  close.append(tag).push_back('>');
  std::size_t a = xml.find(open, from);
  if (a == std::string_view::npos || a >= end) return {};
  a += open.size();
  std::size_t b = xml.find(close, a);
  if (b == std::string_view::npos || b + close.size() > end) return {};
  if (after) *after = b + close.size();
  return xml.substr(a, b - a);
}

std::string trim(std::string_view s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return std::string(s.substr(a, b - a));
}

}  // namespace

const char* packet_type_name(std::uint32_t type) {
  static constexpr const char* kNames[] = {"error", "command", "XML",   "data",    "no-more-data",
                                           "C3D file", "event", "discover", "QTM file"};
  return type < std::size(kNames) ? kNames[type] : "unknown";
}

std::vector<std::uint8_t> encode_packet(PacketType type, std::span<const std::uint8_t> payload) {
  std::vector<std::uint8_t> out;
  out.reserve(kHeaderBytes + payload.size());
  put_u32(out, std::uint32_t(kHeaderBytes + payload.size()));
  put_u32(out, std::uint32_t(type));
  out.insert(out.end(), payload.begin(), payload.end());
  return out;
}

std::vector<std::uint8_t> encode_text_packet(PacketType type, std::string_view text) {
  std::vector<std::uint8_t> payload(text.begin(), text.end());
  payload.push_back(0);
  return encode_packet(type, payload);
}

std::string packet_text(const Packet& packet) {
  if (packet.payload.empty()) return {};  // memchr on an empty vector's null data() is undefined
  const auto* p = reinterpret_cast<const char*>(packet.payload.data());
  std::size_t n = packet.payload.size();
  const void* nul = std::memchr(p, 0, n);
  return std::string(p, nul ? static_cast<const char*>(nul) - p : n);
}

std::vector<std::uint8_t> encode_data_3d(const Frame3d& frame) {
  const bool residual = !frame.residuals.empty();
  BONELESS_ASSERT(!residual || frame.residuals.size() == frame.positions.size(), "one residual per marker");
  const std::size_t per_marker = residual ? 16 : 12;
  std::vector<std::uint8_t> payload;
  payload.reserve(16 + 16 + per_marker * frame.positions.size());
  put_u64(payload, frame.timestamp_us);
  put_u32(payload, frame.frame_number);
  put_u32(payload, 1);  // one component
  put_u32(payload, std::uint32_t(16 + per_marker * frame.positions.size()));
  put_u32(payload, residual ? kComponent3dResidual : kComponent3d);
  put_u32(payload, std::uint32_t(frame.positions.size()));
  put_u16(payload, 0);  // 2D drop rate
  put_u16(payload, 0);  // 2D out-of-sync rate
  for (std::size_t i = 0; i < frame.positions.size(); ++i) {
    for (int k = 0; k < 3; ++k) put_f32(payload, frame.positions[i][k]);
    if (residual) put_f32(payload, frame.residuals[i]);
  }
  return encode_packet(PacketType::kData, payload);
}

Frame3d decode_data_3d(const Packet& packet, const std::string& source) {
  if (packet.type != std::uint32_t(PacketType::kData))
    throw InputError(source, "", std::string("expected a data packet, got a ") + packet_type_name(packet.type) + " packet");
  std::string_view bytes(reinterpret_cast<const char*>(packet.payload.data()), packet.payload.size());
  // Offsets in messages count from the packet's first header byte, as the protocol does.
  detail::ByteCursor cur(bytes, source, 0, true);
  Frame3d frame;
  frame.timestamp_us = cur.read<std::uint64_t>("the data packet's timestamp");
  frame.frame_number = cur.read<std::uint32_t>("the data packet's frame number");
  const std::uint32_t components = cur.read<std::uint32_t>("the data packet's component count");
  const std::string where = "frame " + std::to_string(frame.frame_number);
  auto fail = [&](std::size_t offset, const std::string& why) -> void {
    throw InputError(source, where + ", byte " + std::to_string(offset + kHeaderBytes), why);
  };
  bool found = false;
  for (std::uint32_t c = 0; c < components; ++c) {
    const std::size_t start = cur.offset();
    if (cur.remaining() < 8) fail(start, "component " + std::to_string(c) + " of " + std::to_string(components) + " is cut short");
    const std::uint32_t size = cur.read_unchecked<std::uint32_t>();
    const std::uint32_t type = cur.read_unchecked<std::uint32_t>();
    if (size < 8 || size - 8 > cur.remaining())
      fail(start, "component " + std::to_string(c) + " states " + std::to_string(size) + " bytes, " +
                      std::to_string(cur.remaining() + 8) + " remain in the packet");
    if (found || (type != kComponent3d && type != kComponent3dResidual)) {
      cur.skip(size - 8, "a component");
      continue;
    }
    const std::size_t per_marker = type == kComponent3dResidual ? 16 : 12;
    if (size < 16) fail(start, "3D component of " + std::to_string(size) + " bytes has no marker count");
    const std::uint32_t markers = cur.read_unchecked<std::uint32_t>();
    cur.skip(4, "the 3D component's drop rates");
    if (markers > (size - 16) / per_marker || (size - 16) != markers * per_marker)
      fail(start, "3D component states " + std::to_string(markers) + " markers in " + std::to_string(size) + " bytes");
    frame.positions.resize(markers);
    if (per_marker == 16) frame.residuals.resize(markers);
    for (std::uint32_t m = 0; m < markers; ++m) {
      for (int k = 0; k < 3; ++k) frame.positions[m][k] = cur.read_unchecked<float>();
      if (per_marker == 16) frame.residuals[m] = cur.read_unchecked<float>();
    }
    found = true;
  }
  if (!found) throw InputError(source, where, "the data packet has no 3D component (stream 3D or 3DRes)");
  return frame;
}

std::string encode_parameters_xml(const Parameters3d& parameters) {
  std::string xml = "<QTM_Parameters_Ver_" + std::to_string(kVersionMajor) + "." + std::to_string(kVersionMinor) + ">\n";
  if (parameters.frequency > 0) {
    char freq[32];
    std::snprintf(freq, sizeof freq, "%.10g", parameters.frequency);
    xml += "  <General>\n    <Frequency>" + std::string(freq) + "</Frequency>\n  </General>\n";
  }
  xml += "  <The_3D>\n";
  if (!parameters.axis_upwards.empty()) xml += "    <AxisUpwards>" + xml_escape(parameters.axis_upwards) + "</AxisUpwards>\n";
  xml += "    <Labels>" + std::to_string(parameters.labels.size()) + "</Labels>\n";
  for (const std::string& label : parameters.labels)
    xml += "    <Label>\n      <Name>" + xml_escape(label) + "</Name>\n      <RGBColor>65280</RGBColor>\n    </Label>\n";
  xml += "  </The_3D>\n</QTM_Parameters_Ver_" + std::to_string(kVersionMajor) + "." + std::to_string(kVersionMinor) + ">\n";
  return xml;
}

Parameters3d decode_parameters_xml(std::string_view xml, const std::string& source) {
  Parameters3d out;
  std::size_t the3d_end = 0;
  const std::size_t the3d_at = xml.find("<The_3D>");
  std::string_view the3d = element(xml, "The_3D", 0, xml.size(), &the3d_end);
  if (the3d_at == std::string_view::npos || the3d_end == 0)
    throw InputError(source, "GetParameters 3D", "the parameters XML has no <The_3D> element");
  const std::size_t base = the3d_at + 8;
  std::size_t pos = 0;
  while (true) {
    std::size_t after = 0;
    std::string_view label = element(the3d, "Label", pos, the3d.size(), &after);
    if (after == 0) break;
    std::size_t name_end = 0;
    std::string_view name = element(label, "Name", 0, label.size(), &name_end);
    if (name_end == 0)
      throw InputError(source, "GetParameters 3D, byte " + std::to_string(base + pos),
                       "label " + std::to_string(out.labels.size()) + " has no <Name>");
    out.labels.push_back(xml_unescape(trim(name)));
    pos = after;
  }
  std::size_t axis_end = 0;
  std::string_view axis = element(the3d, "AxisUpwards", 0, the3d.size(), &axis_end);
  if (axis_end) out.axis_upwards = trim(axis);
  std::size_t general_end = 0;
  std::string_view general = element(xml, "General", 0, xml.size(), &general_end);
  if (general_end) {
    std::size_t freq_end = 0;
    std::string_view freq = element(general, "Frequency", 0, general.size(), &freq_end);
    if (freq_end) {
      const std::string text = trim(freq);
      char* end = nullptr;
      const double f = std::strtod(text.c_str(), &end);
      if (end == text.c_str() || *end != '\0' || !std::isfinite(f) || f <= 0)
        throw InputError(source, "GetParameters General", "frequency \"" + text + "\" is not a positive number");
      out.frequency = f;
    }
  }
  return out;
}

void PacketAssembler::feed(std::span<const std::uint8_t> bytes) {
  if (start_ > 0 && start_ == buffer_.size()) {
    buffer_.clear();
    start_ = 0;
  } else if (start_ > (1u << 20)) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + std::ptrdiff_t(start_));
    start_ = 0;
  }
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
}

std::optional<Packet> PacketAssembler::next() {
  if (buffered() < kHeaderBytes) return std::nullopt;
  std::string_view view(reinterpret_cast<const char*>(buffer_.data() + start_), buffered());
  detail::ByteCursor cur(view, source_, 0, true);
  const std::uint32_t size = cur.read_unchecked<std::uint32_t>();
  const std::uint32_t type = cur.read_unchecked<std::uint32_t>();
  const std::string where = "byte " + std::to_string(consumed_) + " of the stream";
  if (size < kHeaderBytes || size > kMaxPacketBytes)
    throw InputError(source_, where, "packet size " + std::to_string(size) + " is outside 8.." + std::to_string(kMaxPacketBytes));
  if (type > std::uint32_t(PacketType::kQtmFile))
    throw InputError(source_, where, "unknown packet type " + std::to_string(type));
  if (buffered() < size) return std::nullopt;
  Packet p;
  p.type = type;
  p.payload.assign(buffer_.begin() + std::ptrdiff_t(start_ + kHeaderBytes), buffer_.begin() + std::ptrdiff_t(start_ + size));
  start_ += size;
  consumed_ += size;
  return p;
}

}  // namespace boneless::mocap::qtm
