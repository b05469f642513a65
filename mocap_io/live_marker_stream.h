// Live marker input: a MarkerStream fed by a Qualisys Track Manager real-time server (QTM RT
// protocol over TCP; `boneless serve` replays a clip the same way). The player reads it like a
// file: read(i) returns the newest frame that arrived after the one read before, waiting for one
// when none is new. Frames that arrive while the player is busy are dropped, never queued, so
// latency does not build up (stats().dropped counts them).
//
// Connection: version negotiation ("Version 1.19"), `GetParameters General 3D` (labels and
// rate), `StreamFrames AllFrames 3DRes`. A marker QTM did not see (NaN or residual < 0) is
// invalid for that frame. When the connection drops, a background thread reconnects (for up to
// LiveOptions::reconnect_for) and refuses a server whose labels changed.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "mocap_io/marker_stream.h"
#include "mocap_io/qtm_protocol.h"
#include "mocap_io/tcp_socket.h"

namespace boneless::mocap {

struct LiveOptions {
  std::chrono::milliseconds connect_timeout{3000};
  std::chrono::milliseconds frame_timeout{3000};   // read() waits this long for a new frame
  std::chrono::milliseconds reconnect_for{5000};   // keep trying this long after a drop
  std::int64_t frames = -1;                        // frame_count() (-1: unbounded)
};

struct LiveStats {
  std::uint64_t received = 0;    // data frames that arrived
  std::uint64_t delivered = 0;   // frames returned by read()
  std::uint64_t dropped = 0;     // arrived and superseded before a read() took them
  std::uint64_t reconnects = 0;
  // Per delivered frame: milliseconds from the packet's arrival to read() handing it over.
  std::vector<double> wait_ms;
};

class LiveMarkerStream : public MarkerStream {
 public:
  // Connects and starts streaming. Throws InputError("host:port", ...) when the server cannot be
  // reached, refuses the protocol version, or sends no 3D labels.
  LiveMarkerStream(std::string host, int port, LiveOptions options = {});
  ~LiveMarkerStream() override;

  const std::vector<std::string>& labels() const override { return labels_; }
  double rate() const override { return rate_; }
  const std::string& units() const override { return units_; }
  std::int64_t frame_count() const override;
  // Waits for a frame newer than the last one read; `frame` only labels errors. Throws
  // InputError when none arrives within frame_timeout, the server ended the stream ("no more
  // data"), the connection could not be restored, or a packet is malformed.
  void read(std::int64_t frame, MarkerFrame& out) override;

  const std::string& source() const { return source_; }
  // The server's up axis as it states it ("+Z"; QTM's <AxisUpwards>), "" when it does not.
  const std::string& axis_upwards() const { return axis_upwards_; }
  LiveStats stats() const;
  // The QTM frame number of the last frame read.
  std::uint32_t last_frame_number() const { return last_number_; }
  // Arrival time (steady clock) of the last frame read, for latency to display.
  std::chrono::steady_clock::time_point last_arrival() const { return last_arrival_; }

 private:
  struct Session;
  std::unique_ptr<Session> open_session();
  void receive_loop();

  std::string host_;
  int port_;
  LiveOptions options_;
  std::string source_, units_ = "mm", axis_upwards_;
  std::vector<std::string> labels_;
  double rate_ = 0;

  std::unique_ptr<Session> session_;  // owned by the receive thread after construction
  std::thread thread_;
  mutable std::mutex mutex_;
  std::condition_variable arrived_;
  bool stopping_ = false;
  std::optional<qtm::Frame3d> newest_;        // not yet read
  std::chrono::steady_clock::time_point newest_arrival_;
  std::optional<std::string> failure_;        // why the stream cannot go on
  LiveStats stats_;
  std::optional<std::uint64_t> first_timestamp_;
  std::uint32_t last_number_ = 0;
  std::chrono::steady_clock::time_point last_arrival_;
};

}  // namespace boneless::mocap
