// A replay server for the QTM real-time protocol: serves a recorded clip (any MarkerStream) to
// one client at a time on 127.0.0.1, as Qualisys Track Manager serves a live capture, so the live
// input is tested and demonstrated without cameras (`boneless serve`).
//
// Commands understood: Version [X.Y], QTMVersion, GetParameters (General, 3D, All),
// StreamFrames (AllFrames | Frequency:N | FrequencyDivisor:N; 3D or 3DRes; TCP only),
// StreamFrames Stop, GetCurrentFrame 3D|3DRes. Anything else gets an error packet ("Parse
// error"), as QTM answers. Frames are paced in real time at the clip's rate (or `rate`); at the
// end of the clip the server sends "no more data" unless it loops.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "mocap_io/marker_stream.h"
#include "mocap_io/tcp_socket.h"

namespace boneless::mocap {

struct ReplayOptions {
  double rate = 0;              // frames per second sent; 0: the clip's rate (30 when it states none)
  bool loop = false;            // start over at the end instead of sending "no more data"
  std::int64_t first_frame = 0; // clip range served, end exclusive; -1: to the end
  std::int64_t end_frame = -1;
  // Test hook: drop the client's connection after this many data frames (-1: never), as a
  // crashing server would.
  std::int64_t drop_after_frames = -1;
};

struct ReplayStats {
  std::uint64_t frames_sent = 0;
  std::uint64_t clients = 0;
};

class QtmReplayServer {
 public:
  // Listens at once on 127.0.0.1:port (0: a free port, see port()). The clip's positions are
  // sent in millimetres (converted from its units; a clip without units, BVH, is sent as it is).
  // Throws InputError when the port is taken or the clip has no frames.
  QtmReplayServer(std::unique_ptr<MarkerStream> clip, std::string clip_name, int port, ReplayOptions options);
  ~QtmReplayServer();  // stops and joins
  QtmReplayServer(const QtmReplayServer&) = delete;
  QtmReplayServer& operator=(const QtmReplayServer&) = delete;

  int port() const { return listener_.port(); }
  // Serves clients on a background thread until stop().
  void start();
  // Serves clients on this thread until stop() (from another thread or a signal handler's flag).
  void run();
  void stop();
  ReplayStats stats() const;
  // Called (on the serving thread) with one line per event: a client connected, streaming began,
  // the clip ended, an error packet was sent. Set before start().
  std::function<void(const std::string&)> log;

 private:
  void serve_client(TcpSocket& client);
  void say(const std::string& line) const;

  std::unique_ptr<MarkerStream> clip_;
  std::string clip_name_;
  ReplayOptions options_;
  double rate_ = 30.0, to_mm_ = 1.0;
  std::string axis_upwards_;  // "+Y", ...: sent in <The_3D><AxisUpwards>
  std::int64_t first_ = 0, end_ = 0;
  TcpListener listener_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  mutable std::mutex stats_mutex_;
  ReplayStats stats_;
};

}  // namespace boneless::mocap
