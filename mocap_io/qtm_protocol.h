// The Qualisys Track Manager real-time protocol (QTM RT, version 1.x, little-endian port), the
// part a marker client and a replay server need: packet framing, command and XML strings, the
// 3D and 3D-with-residuals data components, the marker labels of `GetParameters 3D`.
// Written from the protocol's public description; pure functions, no sockets (tcp_socket.h and
// qtm_client.h / qtm_server.h move the bytes).
//
// A packet is [size u32][type u32][payload], size counting the 8-byte header. Data payloads are
// [timestamp u64 (microseconds)][frame u32][component count u32] then components, each
// [size u32][type u32][body]; a 3D body is [markers u32][2D drop rate u16][out-of-sync rate u16]
// then x, y, z (f32, millimetres) per marker, with a residual f32 after each in 3DRes. A marker
// that was not seen is NaN (residual < 0).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/types.h"

namespace boneless::mocap::qtm {

enum class PacketType : std::uint32_t {
  kError = 0,
  kCommand = 1,
  kXml = 2,
  kData = 3,
  kNoMoreData = 4,
  kC3dFile = 5,
  kEvent = 6,
  kDiscover = 7,
  kQtmFile = 8,
};
const char* packet_type_name(std::uint32_t type);

constexpr std::uint32_t kComponent3d = 1;
constexpr std::uint32_t kComponent3dResidual = 9;
constexpr std::size_t kHeaderBytes = 8;
// Larger packets are refused as malformed (a 3D frame of 10,000 markers is 160 KB).
constexpr std::size_t kMaxPacketBytes = 16u << 20;
// The protocol version both sides speak (the 3D components are unchanged since 1.2).
constexpr int kVersionMajor = 1, kVersionMinor = 19;
// QTM's port for the little-endian protocol (its base port 22222 only speaks version 1.0).
constexpr int kDefaultPort = 22223;

struct Packet {
  std::uint32_t type = 0;
  std::vector<std::uint8_t> payload;  // the bytes after the header
};

// Header + payload as sent on the wire.
std::vector<std::uint8_t> encode_packet(PacketType type, std::span<const std::uint8_t> payload);
// A command, error or XML packet: the text followed by one NUL.
std::vector<std::uint8_t> encode_text_packet(PacketType type, std::string_view text);
// The text of a command, error or XML packet, up to its NUL (or its end).
std::string packet_text(const Packet& packet);

// One frame of labelled 3D markers.
struct Frame3d {
  std::uint64_t timestamp_us = 0;
  std::uint32_t frame_number = 0;
  std::vector<Vec3f> positions;  // millimetres; NaN where the marker was not seen
  std::vector<float> residuals;  // one per marker; < 0 where not seen (empty: 3D without residuals)
};

// A data packet holding one 3DRes component (one 3D component when residuals is empty).
std::vector<std::uint8_t> encode_data_3d(const Frame3d& frame);
// Reads the 3D (or 3DRes) component of a data packet; other components are skipped. Throws
// InputError(source, "frame N, byte K", why) for a component that overruns the packet, a marker
// count that does not fit, or a data packet without a 3D component.
Frame3d decode_data_3d(const Packet& packet, const std::string& source);

struct Parameters3d {
  std::vector<std::string> labels;
  double frequency = 0;       // <General><Frequency>; 0 when not sent
  std::string axis_upwards;   // "+Z" and the like; "" when not sent
};
// The XML answer to `GetParameters General 3D`.
std::string encode_parameters_xml(const Parameters3d& parameters);
// Reads the labels (<The_3D><Label><Name>), the frequency and the up axis. Throws InputError when
// there is no <The_3D> element, or a <Label> has no <Name>.
Parameters3d decode_parameters_xml(std::string_view xml, const std::string& source);

// Splits a byte stream into packets. feed() any chunk as it arrives; next() returns whole
// packets in order. A header whose size is below 8 or above kMaxPacketBytes, or an unknown packet
// type, throws InputError(source, "byte N of the stream", why): after that the stream cannot be
// resynchronised and the connection must be closed.
class PacketAssembler {
 public:
  explicit PacketAssembler(std::string source) : source_(std::move(source)) {}
  void feed(std::span<const std::uint8_t> bytes);
  std::optional<Packet> next();
  std::size_t buffered() const { return buffer_.size() - start_; }

 private:
  std::string source_;
  std::vector<std::uint8_t> buffer_;
  std::size_t start_ = 0;
  std::uint64_t consumed_ = 0;  // stream offset of buffer_[start_]
};

}  // namespace boneless::mocap::qtm
