// QTM RT packets: the bytes we write against the protocol's layout read independently, round
// trips, and every truncated or corrupted packet failing with a clear error.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "core/error.h"
#include "mocap_io/qtm_protocol.h"
#include "mocap_io/tcp_socket.h"

namespace boneless::mocap::qtm {
namespace {

std::uint32_t u32_at(const std::vector<std::uint8_t>& b, std::size_t at) {
  return std::uint32_t(b[at]) | std::uint32_t(b[at + 1]) << 8 | std::uint32_t(b[at + 2]) << 16 | std::uint32_t(b[at + 3]) << 24;
}
float f32_at(const std::vector<std::uint8_t>& b, std::size_t at) {
  const std::uint32_t v = u32_at(b, at);
  float f;
  std::memcpy(&f, &v, 4);
  return f;
}

Frame3d sample_frame() {
  Frame3d f;
  f.timestamp_us = 1234567890123ull;
  f.frame_number = 4242;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  f.positions = {Vec3f(1.5f, -2.25f, 1000.0f), Vec3f(nan, nan, nan), Vec3f(-0.125f, 3e5f, 7.0f)};
  f.residuals = {0.5f, -1.0f, 1.25f};
  return f;
}

Packet as_packet(const std::vector<std::uint8_t>& wire) {
  Packet p;
  p.type = u32_at(wire, 4);
  p.payload.assign(wire.begin() + 8, wire.end());
  return p;
}

// Offsets from the protocol description, not from our decoder.
TEST(QtmProtocol, DataPacketBytesFollowTheProtocolLayout) {
  const Frame3d f = sample_frame();
  const std::vector<std::uint8_t> b = encode_data_3d(f);
  ASSERT_EQ(b.size(), 8u + 16u + 16u + 3u * 16u);
  EXPECT_EQ(u32_at(b, 0), b.size());                     // packet size includes the header
  EXPECT_EQ(u32_at(b, 4), 3u);                           // data packet
  EXPECT_EQ(u32_at(b, 8), std::uint32_t(f.timestamp_us & 0xffffffffu));
  EXPECT_EQ(u32_at(b, 12), std::uint32_t(f.timestamp_us >> 32));
  EXPECT_EQ(u32_at(b, 16), 4242u);                       // frame number
  EXPECT_EQ(u32_at(b, 20), 1u);                          // component count
  EXPECT_EQ(u32_at(b, 24), 16u + 3u * 16u);              // component size
  EXPECT_EQ(u32_at(b, 28), 9u);                          // 3D with residuals
  EXPECT_EQ(u32_at(b, 32), 3u);                          // marker count
  EXPECT_FLOAT_EQ(f32_at(b, 40), 1.5f);
  EXPECT_FLOAT_EQ(f32_at(b, 44), -2.25f);
  EXPECT_FLOAT_EQ(f32_at(b, 48), 1000.0f);
  EXPECT_FLOAT_EQ(f32_at(b, 52), 0.5f);
  EXPECT_TRUE(std::isnan(f32_at(b, 56)));
  EXPECT_FLOAT_EQ(f32_at(b, 68), -1.0f);
  EXPECT_FLOAT_EQ(f32_at(b, 76), 3e5f);
}

TEST(QtmProtocol, DataRoundTripWithAndWithoutResiduals) {
  for (bool residuals : {true, false}) {
    Frame3d f = sample_frame();
    if (!residuals) f.residuals.clear();
    const Frame3d back = decode_data_3d(as_packet(encode_data_3d(f)), "test");
    EXPECT_EQ(back.timestamp_us, f.timestamp_us);
    EXPECT_EQ(back.frame_number, f.frame_number);
    ASSERT_EQ(back.positions.size(), 3u);
    EXPECT_EQ(back.positions[0], f.positions[0]);
    EXPECT_TRUE(std::isnan(back.positions[1].x()));
    EXPECT_EQ(back.positions[2], f.positions[2]);
    EXPECT_EQ(back.residuals.size(), residuals ? 3u : 0u);
    if (residuals) {
      EXPECT_EQ(back.residuals[1], -1.0f);
    }
  }
}

TEST(QtmProtocol, OtherComponentsBeforeThe3dAreSkipped) {
  // An analog component (type 3, 12 bytes of body) in front of the 3D one.
  std::vector<std::uint8_t> wire = encode_data_3d(sample_frame());
  std::vector<std::uint8_t> payload(wire.begin() + 8, wire.end());
  payload[12] = 2;  // two components
  const std::uint8_t analog[20] = {20, 0, 0, 0, 3, 0, 0, 0, 1, 0, 0, 0, 9, 9, 9, 9, 9, 9, 9, 9};
  payload.insert(payload.begin() + 16, std::begin(analog), std::end(analog));
  Packet p{3, payload};
  EXPECT_EQ(decode_data_3d(p, "test").positions.size(), 3u);
}

TEST(QtmProtocol, EveryTruncationOfADataPacketIsAClearError) {
  const Packet whole = as_packet(encode_data_3d(sample_frame()));
  for (std::size_t n = 0; n < whole.payload.size(); ++n) {
    Packet cut{whole.type, std::vector<std::uint8_t>(whole.payload.begin(), whole.payload.begin() + std::ptrdiff_t(n))};
    try {
      decode_data_3d(cut, "qtm://x");
      ADD_FAILURE() << "a payload of " << n << " bytes decoded";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "qtm://x");
      EXPECT_FALSE(e.reason().empty());
    }
  }
}

TEST(QtmProtocol, EveryByteFlipDecodesOrFailsCleanly) {
  const Packet whole = as_packet(encode_data_3d(sample_frame()));
  int refused = 0;
  for (std::size_t i = 0; i < whole.payload.size(); ++i) {
    for (std::uint8_t flip : {std::uint8_t(0x01), std::uint8_t(0x80), std::uint8_t(0xff)}) {
      Packet p = whole;
      p.payload[i] ^= flip;
      try {
        const Frame3d f = decode_data_3d(p, "test");
        EXPECT_LE(f.positions.size(), 3u);
      } catch (const InputError&) {
        ++refused;
      }
    }
  }
  EXPECT_GT(refused, 0);  // the count and size fields are checked
}

TEST(QtmProtocol, ComponentCountOrMarkerCountThatDoesNotFitIsRefused) {
  std::vector<std::uint8_t> wire = encode_data_3d(sample_frame());
  Packet p = as_packet(wire);
  p.payload[24] = 200;  // marker count 200 in a 3-marker component
  EXPECT_THROW(decode_data_3d(p, "t"), InputError);
  p = as_packet(wire);
  p.payload[12] = 5;  // five components, one present
  EXPECT_THROW(decode_data_3d(p, "t"), InputError);
  p = as_packet(wire);
  p.payload[20] = 4;  // the 3D component becomes type 4 (force): no 3D left
  try {
    decode_data_3d(p, "t");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no 3D component"), std::string::npos) << e.what();
  }
  EXPECT_THROW(decode_data_3d(Packet{1, {}}, "t"), InputError);  // not a data packet
}

TEST(QtmProtocol, AssemblerSplitsAStreamFedByteByByte) {
  std::vector<std::uint8_t> stream = encode_text_packet(PacketType::kCommand, "QTM RT Interface connected");
  const auto data = encode_data_3d(sample_frame());
  stream.insert(stream.end(), data.begin(), data.end());
  const auto tail = encode_packet(PacketType::kNoMoreData, {});
  stream.insert(stream.end(), tail.begin(), tail.end());
  PacketAssembler a("s");
  std::vector<Packet> got;
  for (std::uint8_t byte : stream) {
    a.feed(std::span(&byte, 1));
    while (auto p = a.next()) got.push_back(*p);
  }
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(packet_text(got[0]), "QTM RT Interface connected");
  EXPECT_EQ(got[1].type, 3u);
  EXPECT_EQ(decode_data_3d(got[1], "s").frame_number, 4242u);
  EXPECT_EQ(got[2].type, 4u);
  EXPECT_TRUE(got[2].payload.empty());
  EXPECT_EQ(packet_text(got[2]), "");  // an empty payload (found by qtm_fuzz under UBSan)
  EXPECT_EQ(a.buffered(), 0u);
}

TEST(QtmProtocol, AssemblerRefusesImpossibleHeaders) {
  auto header = [](std::uint32_t size, std::uint32_t type) {
    std::vector<std::uint8_t> h(8);
    std::memcpy(h.data(), &size, 4);
    std::memcpy(h.data() + 4, &type, 4);
    return h;
  };
  for (auto [size, type] : {std::pair<std::uint32_t, std::uint32_t>{4, 1}, {0xfffffff0u, 3}, {16, 77}}) {
    PacketAssembler a("qtm://peer");
    a.feed(header(size, type));
    try {
      a.next();
      ADD_FAILURE() << size << " " << type;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "qtm://peer");
      EXPECT_EQ(e.where(), "byte 0 of the stream");
    }
  }
}

TEST(QtmProtocol, ParametersXmlRoundTripAndErrors) {
  Parameters3d p;
  p.labels = {"LFHD", "Subject:R&KNE", "<odd>"};
  p.frequency = 120;
  p.axis_upwards = "+Z";
  const Parameters3d back = decode_parameters_xml(encode_parameters_xml(p), "x");
  EXPECT_EQ(back.labels, p.labels);
  EXPECT_EQ(back.frequency, 120);
  EXPECT_EQ(back.axis_upwards, "+Z");
  // As QTM writes it, with other elements around the labels.
  const Parameters3d qtm = decode_parameters_xml(
      "<QTM_Parameters_Ver_1.19><General><Frequency> 100 </Frequency><Capture_Time>10</Capture_Time></General>"
      "<The_3D><AxisUpwards>+Z</AxisUpwards><CalibrationTime>x</CalibrationTime><Labels>2</Labels>"
      "<Label><Name>A</Name><RGBColor>255</RGBColor></Label><Label><Name>B</Name><RGBColor>0</RGBColor></Label>"
      "</The_3D></QTM_Parameters_Ver_1.19>",
      "x");
  EXPECT_EQ(qtm.labels, (std::vector<std::string>{"A", "B"}));
  EXPECT_EQ(qtm.frequency, 100);
  EXPECT_THROW(decode_parameters_xml("<QTM_Parameters_Ver_1.19><General/></QTM_Parameters_Ver_1.19>", "x"), InputError);
  EXPECT_THROW(decode_parameters_xml("<The_3D><Label><RGBColor>1</RGBColor></Label></The_3D>", "x"), InputError);
  EXPECT_THROW(decode_parameters_xml("<General><Frequency>fast</Frequency></General><The_3D></The_3D>", "x"), InputError);
  EXPECT_THROW(decode_parameters_xml("<The_3D><Label><Name>A</Name></Label>", "x"), InputError);  // never closed
}

TEST(QtmProtocol, HostAndPortParsing) {
  std::string host;
  int port = 0;
  parse_host_port("127.0.0.1", 22223, host, port);
  EXPECT_EQ(host, "127.0.0.1");
  EXPECT_EQ(port, 22223);
  parse_host_port("mocap-pc:4000", 22223, host, port);
  EXPECT_EQ(host, "mocap-pc");
  EXPECT_EQ(port, 4000);
  parse_host_port("[::1]:5000", 22223, host, port);
  EXPECT_EQ(host, "::1");
  EXPECT_EQ(port, 5000);
  parse_host_port("::1", 22223, host, port);
  EXPECT_EQ(host, "::1");
  EXPECT_EQ(port, 22223);
  for (const char* bad : {"", ":80", "host:", "host:0", "host:70000", "host:12x", "[::1", "[::1]80"})
    EXPECT_THROW(parse_host_port(bad, 22223, host, port), InputError) << bad;
}

}  // namespace
}  // namespace boneless::mocap::qtm
