// `boneless serve CLIP.c3d|.bvh [--port 22223] [--rate N] [--loop] [--frames A:B]`: replays a clip
// over the Qualisys Track Manager real-time protocol on 127.0.0.1, in real time, so live input
// (`play --live`, any QTM RT client) can be tried without cameras.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <thread>

#include "cli/command.h"
#include "core/error.h"
#include "mocap_io/marker_stream.h"
#include "mocap_io/qtm_protocol.h"
#include "mocap_io/qtm_server.h"

namespace boneless::cli {
namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void on_signal(int) { g_interrupted = true; }

struct ServeOptions {
  std::string clip;
  int port = mocap::qtm::kDefaultPort;
  double rate = 0;
  bool loop = false;
  std::string frames;
  double seconds = 0;
};

void parse_range(const std::string& text, mocap::ReplayOptions& o) {
  const std::size_t colon = text.find(':');
  if (colon == std::string::npos) throw InputError("--frames", "", "\"" + text + "\" is not A:B");
  auto number = [&](const std::string& part, std::int64_t fallback) -> std::int64_t {
    if (part.empty()) return fallback;
    char* end = nullptr;
    const long long v = std::strtoll(part.c_str(), &end, 10);
    if (*end != '\0' || v < 0) throw InputError("--frames", "", "\"" + text + "\": \"" + part + "\" is not a frame number");
    return v;
  };
  o.first_frame = number(text.substr(0, colon), 0);
  o.end_frame = number(text.substr(colon + 1), -1);
}

Registration reg{{"serve", "Replay a clip over the QTM real-time protocol on 127.0.0.1 (live input without cameras)",
                  [](CLI::App& sub) {
                    auto o = std::make_shared<ServeOptions>();
                    sub.add_option("clip", o->clip, "C3D or BVH clip to replay")->required();
                    sub.add_option("--port", o->port, "TCP port on 127.0.0.1 (QTM's little-endian port by default)");
                    sub.add_option("--rate", o->rate, "frames per second sent (default: the clip's)");
                    sub.add_flag("--loop", o->loop, "start over at the end instead of sending \"no more data\"");
                    sub.add_option("--frames", o->frames, "A:B, the clip frames served (B exclusive)");
                    sub.add_option("--seconds", o->seconds, "stop after this long (default: until Ctrl-C)");
                    return std::function<int()>([o] {
                      if (o->port < 0 || o->port > 65535) throw InputError("--port", "", "must be in 0..65535");
                      if (o->rate < 0) throw InputError("--rate", "", "must be positive");
                      mocap::ReplayOptions options;
                      options.rate = o->rate;
                      options.loop = o->loop;
                      if (!o->frames.empty()) parse_range(o->frames, options);
                      auto stream = mocap::open_marker_stream(o->clip);
                      const std::size_t markers = stream->marker_count();
                      const double clip_rate = stream->rate();
                      mocap::QtmReplayServer server(std::move(stream), o->clip, o->port, options);
                      server.log = [](const std::string& line) { std::fprintf(stderr, "serve: %s\n", line.c_str()); };
                      std::fprintf(stderr, "serve: %s (%zu markers, %.6g Hz) on 127.0.0.1:%d; Ctrl-C stops\n", o->clip.c_str(),
                                   markers, o->rate > 0 ? o->rate : clip_rate, server.port());
                      std::signal(SIGINT, on_signal);
                      std::signal(SIGTERM, on_signal);
                      server.start();
                      const auto start = std::chrono::steady_clock::now();
                      while (!g_interrupted) {
                        std::this_thread::sleep_for(std::chrono::milliseconds(50));
                        if (o->seconds > 0 &&
                            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= o->seconds)
                          break;
                      }
                      server.stop();
                      const mocap::ReplayStats s = server.stats();
                      std::fprintf(stderr, "serve: stopped after %llu frames to %llu clients\n", (unsigned long long)s.frames_sent,
                                   (unsigned long long)s.clients);
                      return kExitOk;
                    });
                  }}};

}  // namespace
}  // namespace boneless::cli
