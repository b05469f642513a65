// Live input over loopback: the replay server and the client agree on every marker, late frames
// are dropped rather than queued, and a server that dies, lies or refuses fails with a clear
// message instead of a crash or a hang.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

#include "core/error.h"
#include "mocap_io/live_marker_stream.h"
#include "mocap_io/marker_test_stream.h"
#include "mocap_io/qtm_protocol.h"
#include "mocap_io/qtm_server.h"

namespace boneless::mocap {
namespace {

using namespace std::chrono_literals;

// Marker m of frame f, in metres: distinct per marker and frame; marker 2 is missing every 7th frame.
void fill_frame(std::int64_t f, MarkerFrame& out) {
  for (std::size_t m = 0; m < out.positions.size(); ++m)
    out.positions[m] = Vec3f(0.01f * float(f), 0.1f * float(m), std::sin(0.05f * float(f + std::int64_t(m))));
  if (f % 7 == 0) out.valid[2] = 0;
}

std::unique_ptr<MarkerStream> clip(std::int64_t frames, double rate) {
  return std::make_unique<test_util::FunctionStream>(std::vector<std::string>{"LFHD", "RFHD", "LWRA", "RWRA"}, frames, rate,
                                                    "m", fill_frame);
}

LiveOptions quick() {
  LiveOptions o;
  o.connect_timeout = 5000ms;
  o.frame_timeout = 5000ms;
  o.reconnect_for = 1500ms;
  return o;
}

TEST(LiveStream, EveryFrameReadMatchesTheClipInMillimetres) {
  QtmReplayServer server(clip(240, 120), "generated", 0, {});
  server.start();
  LiveMarkerStream live("127.0.0.1", server.port(), quick());
  EXPECT_EQ(live.labels(), (std::vector<std::string>{"LFHD", "RFHD", "LWRA", "RWRA"}));
  EXPECT_EQ(live.rate(), 120);
  EXPECT_EQ(live.units(), "mm");
  MarkerFrame got, want;
  auto reference = clip(240, 120);
  std::uint32_t previous = 0, first_number = 0;
  int missing_seen = 0;
  for (int i = 0; i < 60; ++i) {
    live.read(i, got);
    const std::uint32_t number = live.last_frame_number();
    if (i > 0) {
      EXPECT_GT(number, previous);  // newest first, never an old frame again
    }
    previous = number;
    if (i == 0) first_number = number;
    reference->read(number, want);
    ASSERT_EQ(got.positions.size(), 4u);
    for (std::size_t m = 0; m < 4; ++m) {
      ASSERT_EQ(got.valid[m], want.valid[m]) << "frame " << number << " marker " << m;
      if (!want.valid[m]) {
        ++missing_seen;
        continue;
      }
      EXPECT_NEAR((got.positions[m] - want.positions[m] * 1000.0f).norm(), 0.0f, 1e-3f) << number;
    }
    EXPECT_NEAR(got.time, double(number - first_number) / 120.0, 1e-5);  // seconds from the first frame read
  }
  EXPECT_GT(missing_seen, 0);
  const LiveStats s = live.stats();
  EXPECT_EQ(s.delivered, 60u);
  EXPECT_EQ(s.wait_ms.size(), 60u);
}

TEST(LiveStream, ASlowReaderGetsTheNewestFrameAndDropsTheRest) {
  QtmReplayServer server(clip(100000, 120), "generated", 0, {});
  server.start();
  LiveMarkerStream live("127.0.0.1", server.port(), quick());
  MarkerFrame f;
  live.read(0, f);
  for (int i = 1; i <= 5; ++i) {
    std::this_thread::sleep_for(100ms);  // ~12 frames arrive meanwhile
    const std::uint32_t before = live.last_frame_number();
    live.read(i, f);
    EXPECT_GE(live.last_frame_number() - before, 5u);  // skipped ahead, not the next queued frame
  }
  const LiveStats s = live.stats();
  EXPECT_GE(s.dropped, 25u);
  EXPECT_EQ(s.delivered, 6u);
  // Every frame that arrived was handed over or dropped (at most one waits now).
  EXPECT_LE(s.received - s.delivered - s.dropped, 1u);
  // A frame handed over arrived within about one frame gap (8 ms) plus scheduling; the oldest of
  // a queue would have waited the whole 100 ms sleep.
  for (double w : s.wait_ms) EXPECT_LT(w, 80.0);
}

TEST(LiveStream, ReconnectsAfterTheServerDropsTheConnection) {
  ReplayOptions o;
  o.drop_after_frames = 20;
  QtmReplayServer server(clip(100000, 120), "generated", 0, o);
  server.start();
  LiveMarkerStream live("127.0.0.1", server.port(), quick());
  MarkerFrame f;
  for (int i = 0; i < 45; ++i) live.read(i, f);  // needs at least two connections
  EXPECT_GE(live.stats().reconnects, 1u);
  EXPECT_GE(server.stats().clients, 2u);
}

TEST(LiveStream, AServerThatDiesMidStreamIsAClearErrorNotAHang) {
  ReplayOptions o;
  o.drop_after_frames = 10;
  auto server = std::make_unique<QtmReplayServer>(clip(100000, 120), "generated", 0, o);
  server->start();
  LiveMarkerStream live("127.0.0.1", server->port(), quick());
  MarkerFrame f;
  live.read(0, f);
  server.reset();  // the process is gone: nothing listens any more
  const auto start = std::chrono::steady_clock::now();
  try {
    for (int i = 1; i < 1000; ++i) live.read(i, f);
    ADD_FAILURE() << "read kept returning frames";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("connection lost"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("127.0.0.1"), std::string::npos) << e.what();
  }
  EXPECT_LT(std::chrono::steady_clock::now() - start, 10s);
}

TEST(LiveStream, TheEndOfTheClipIsReported) {
  QtmReplayServer server(clip(30, 240), "generated", 0, {});
  server.start();
  LiveMarkerStream live("127.0.0.1", server.port(), quick());
  MarkerFrame f;
  try {
    for (int i = 0; i < 1000; ++i) live.read(i, f);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no more data"), std::string::npos) << e.what();
  }
}

TEST(LiveStream, NobodyListeningIsAClearError) {
  int port;
  {
    TcpListener probe(0);  // a port that was free a moment ago
    port = probe.port();
  }
  try {
    LiveMarkerStream live("127.0.0.1", port, quick());
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot connect"), std::string::npos) << e.what();
  }
}

// A scripted server: greets, then answers each command from `answers` in order, then sends `extra`.
class FakeServer {
 public:
  FakeServer(std::vector<std::vector<std::uint8_t>> answers, std::vector<std::uint8_t> extra)
      : listener_(0), thread_([this, answers = std::move(answers), extra = std::move(extra)] {
          TcpSocket c = listener_.accept(5000ms);
          if (!c.is_open()) return;
          c.send_all(qtm::encode_text_packet(qtm::PacketType::kCommand, "QTM RT Interface connected"));
          qtm::PacketAssembler a("fake");
          std::vector<std::uint8_t> buf(4096);
          std::size_t next = 0;
          while (!done_ && next <= answers.size()) {
            const long n = c.receive(buf, 50ms);
            if (n == 0) return;
            if (n > 0) a.feed(std::span(buf.data(), std::size_t(n)));
            while (auto p = a.next()) {
              if (next < answers.size()) c.send_all(answers[next]);
              else if (next == answers.size()) c.send_all(extra);
              ++next;
            }
          }
          while (!done_) std::this_thread::sleep_for(20ms);
        }) {}
  ~FakeServer() {
    done_ = true;
    thread_.join();
  }
  int port() const { return listener_.port(); }

 private:
  std::atomic<bool> done_{false};
  TcpListener listener_;
  std::thread thread_;
};

std::vector<std::uint8_t> xml_with(std::vector<std::string> labels) {
  qtm::Parameters3d p;
  p.labels = std::move(labels);
  p.frequency = 100;
  return qtm::encode_text_packet(qtm::PacketType::kXml, qtm::encode_parameters_xml(p));
}

TEST(LiveStream, AMalformedDataPacketIsAClearError) {
  qtm::Frame3d frame;
  frame.frame_number = 9;
  frame.positions = {Vec3f(1, 2, 3), Vec3f(4, 5, 6)};
  std::vector<std::uint8_t> bad = qtm::encode_data_3d(frame);
  bad[32] = 99;  // the 3D component claims 99 markers
  FakeServer fake({qtm::encode_text_packet(qtm::PacketType::kCommand, "Version set to 1.19"), xml_with({"A", "B"})}, bad);
  LiveMarkerStream live("127.0.0.1", fake.port(), quick());
  MarkerFrame f;
  try {
    live.read(0, f);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("99 markers"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("frame 9"), std::string::npos) << e.what();
  }
}

TEST(LiveStream, AFrameWhoseMarkerCountDisagreesWithTheLabelsIsRefused) {
  qtm::Frame3d frame;
  frame.positions = {Vec3f(1, 2, 3)};
  FakeServer fake({qtm::encode_text_packet(qtm::PacketType::kCommand, "Version set to 1.19"), xml_with({"A", "B"})},
                  qtm::encode_data_3d(frame));
  LiveMarkerStream live("127.0.0.1", fake.port(), quick());
  MarkerFrame f;
  EXPECT_THROW(live.read(0, f), InputError);
}

TEST(LiveStream, ARefusedVersionOrNoLabelsIsAClearError) {
  {
    FakeServer fake({qtm::encode_text_packet(qtm::PacketType::kError, "Version NOT supported")}, {});
    try {
      LiveMarkerStream live("127.0.0.1", fake.port(), quick());
      ADD_FAILURE();
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("Version NOT supported"), std::string::npos) << e.what();
    }
  }
  {
    FakeServer fake({qtm::encode_text_packet(qtm::PacketType::kCommand, "Version set to 1.19"), xml_with({})}, {});
    EXPECT_THROW(LiveMarkerStream("127.0.0.1", fake.port(), quick()), InputError);
  }
}

TEST(LiveStream, ServerAnswersUnknownCommandsWithAnError) {
  QtmReplayServer server(clip(10, 100), "generated", 0, {});
  server.start();
  TcpSocket s = TcpSocket::connect("127.0.0.1", server.port(), 5000ms);
  qtm::PacketAssembler a("client");
  std::vector<std::uint8_t> buf(4096);
  auto next = [&] {
    for (int tries = 0; tries < 100; ++tries) {
      if (auto p = a.next()) return *p;
      const long n = s.receive(buf, 100ms);
      if (n > 0) a.feed(std::span(buf.data(), std::size_t(n)));
    }
    ADD_FAILURE() << "no packet";
    return qtm::Packet{};
  };
  EXPECT_EQ(qtm::packet_text(next()), "QTM RT Interface connected");
  s.send_all(qtm::encode_text_packet(qtm::PacketType::kCommand, "Launch rockets"));
  qtm::Packet e = next();
  EXPECT_EQ(e.type, 0u);
  EXPECT_EQ(qtm::packet_text(e), "Parse error");
  s.send_all(qtm::encode_text_packet(qtm::PacketType::kCommand, "Version 1.0"));
  EXPECT_EQ(next().type, 0u);  // 1.0 is big-endian: refused
  s.send_all(qtm::encode_text_packet(qtm::PacketType::kCommand, "GetCurrentFrame 3D"));
  qtm::Packet d = next();
  ASSERT_EQ(d.type, 3u);
  EXPECT_EQ(qtm::decode_data_3d(d, "c").positions.size(), 4u);
  EXPECT_TRUE(qtm::decode_data_3d(d, "c").residuals.empty());
}

}  // namespace
}  // namespace boneless::mocap
