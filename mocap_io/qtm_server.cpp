// The QTM RT replay server (see qtm_server.h).
#include "mocap_io/qtm_server.h"

#include <algorithm>
#include <chrono>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <vector>

#include "core/axis.h"
#include "core/error.h"
#include "mocap_io/qtm_protocol.h"
#include "mocap_io/retarget.h"

namespace boneless::mocap {
namespace {

using Clock = std::chrono::steady_clock;

std::vector<std::string> words(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

bool same(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
         });
}
bool starts_with(std::string_view a, std::string_view prefix) {
  return a.size() >= prefix.size() && same(a.substr(0, prefix.size()), prefix);
}

}  // namespace

QtmReplayServer::QtmReplayServer(std::unique_ptr<MarkerStream> clip, std::string clip_name, int port, ReplayOptions options)
    : clip_(std::move(clip)), clip_name_(std::move(clip_name)), options_(options), listener_(port) {
  const std::int64_t count = clip_->frame_count();
  first_ = std::clamp<std::int64_t>(options_.first_frame, 0, count);
  end_ = options_.end_frame < 0 ? count : std::clamp<std::int64_t>(options_.end_frame, first_, count);
  if (end_ <= first_) throw InputError(clip_name_, "", "no frames to serve (range " + std::to_string(first_) + ".." + std::to_string(end_) + ")");
  rate_ = options_.rate > 0 ? options_.rate : (clip_->rate() > 0 ? clip_->rate() : 30.0);
  if (auto m = meters_per_unit(clip_->units())) to_mm_ = *m * 1000.0;
  // QTM states its up axis with the labels (<AxisUpwards>); a file does not, so it is detected
  // once here and clients need not read frames ahead to find it.
  axis_upwards_ = to_string(detect_up_axis(*clip_, 16));
}

QtmReplayServer::~QtmReplayServer() { stop(); }

void QtmReplayServer::start() {
  thread_ = std::thread([this] { run(); });
}

void QtmReplayServer::stop() {
  stop_ = true;
  listener_.shutdown();
  if (thread_.joinable()) thread_.join();
}

ReplayStats QtmReplayServer::stats() const {
  std::lock_guard lock(stats_mutex_);
  return stats_;
}

void QtmReplayServer::say(const std::string& line) const {
  if (log) log(line);
}

void QtmReplayServer::run() {
  while (!stop_) {
    TcpSocket client = listener_.accept(std::chrono::milliseconds(100));
    if (!client.is_open()) continue;
    {
      std::lock_guard lock(stats_mutex_);
      ++stats_.clients;
    }
    say("client " + client.peer() + " connected");
    try {
      serve_client(client);
    } catch (const InputError& e) {
      say(std::string("client dropped: ") + e.what());
    }
    client.close();
  }
}

void QtmReplayServer::serve_client(TcpSocket& client) {
  using qtm::PacketType;
  client.send_all(qtm::encode_text_packet(PacketType::kCommand, "QTM RT Interface connected"));
  qtm::PacketAssembler assembler(client.peer());
  bool streaming = false, residual = true;
  std::int64_t divisor = 1, frame = first_, sent_to_client = 0;
  Clock::time_point next_send = Clock::now();
  MarkerFrame marker_frame;
  std::vector<std::uint8_t> buffer(64 * 1024);

  auto send_frame = [&](std::int64_t f) {
    clip_->read(f, marker_frame);
    qtm::Frame3d out;
    out.frame_number = std::uint32_t(f);
    out.timestamp_us = std::uint64_t(std::llround(double(f - first_) / rate_ * 1e6));
    out.positions.resize(marker_frame.positions.size());
    if (residual) out.residuals.resize(marker_frame.positions.size());
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (std::size_t m = 0; m < out.positions.size(); ++m) {
      const bool seen = marker_frame.valid[m] != 0;
      out.positions[m] = seen ? Vec3f(marker_frame.positions[m] * float(to_mm_)) : Vec3f(nan, nan, nan);
      if (residual) out.residuals[m] = seen ? 0.0f : -1.0f;
    }
    client.send_all(qtm::encode_data_3d(out));
    std::lock_guard lock(stats_mutex_);
    ++stats_.frames_sent;
  };
  auto send_error = [&](const std::string& why) {
    say("error to " + client.peer() + ": " + why);
    client.send_all(qtm::encode_text_packet(PacketType::kError, why));
  };
  auto components = [&](const std::vector<std::string>& w, std::size_t from) -> int {
    int found = 0;  // 1: 3D, 2: 3DRes
    for (std::size_t i = from; i < w.size(); ++i) {
      if (same(w[i], "3DRes")) found = 2;
      else if (same(w[i], "3D") && found == 0) found = 1;
    }
    return found;
  };

  auto handle = [&](const std::string& command) {
    const std::vector<std::string> w = words(command);
    if (w.empty()) return send_error("Parse error");
    if (same(w[0], "Version")) {
      if (w.size() == 1)
        return client.send_all(qtm::encode_text_packet(
            PacketType::kCommand, "Version is " + std::to_string(qtm::kVersionMajor) + "." + std::to_string(qtm::kVersionMinor)));
      int major = 0, minor = 0;
      if (std::sscanf(w[1].c_str(), "%d.%d", &major, &minor) != 2 || major != 1 || minor < 2 || minor > 26)
        return send_error("Version NOT supported");
      return client.send_all(qtm::encode_text_packet(PacketType::kCommand, "Version set to " + w[1]));
    }
    if (same(w[0], "QTMVersion"))
      return client.send_all(qtm::encode_text_packet(PacketType::kCommand, "QTM Version is boneless serve (replaying " + clip_name_ + ")"));
    if (same(w[0], "GetParameters")) {
      bool general = false, the3d = false;
      for (std::size_t i = 1; i < w.size(); ++i) {
        if (same(w[i], "All")) general = the3d = true;
        if (same(w[i], "General")) general = true;
        if (same(w[i], "3D")) the3d = true;
      }
      if (!general && !the3d) return send_error("Parse error");
      qtm::Parameters3d p;
      p.labels = clip_->labels();
      p.axis_upwards = axis_upwards_;
      if (general) p.frequency = rate_;
      return client.send_all(qtm::encode_text_packet(PacketType::kXml, qtm::encode_parameters_xml(p)));
    }
    if (same(w[0], "GetCurrentFrame")) {
      const int c = components(w, 1);
      if (c == 0) return send_error("No valid components");
      const bool keep = residual;
      residual = c == 2;
      send_frame(std::min(frame, end_ - 1));
      residual = keep;
      return;
    }
    if (same(w[0], "StreamFrames")) {
      if (w.size() >= 2 && same(w[1], "Stop")) {
        streaming = false;
        say("client " + client.peer() + " stopped streaming");
        return;
      }
      if (w.size() < 2) return send_error("Parse error");
      for (std::size_t i = 2; i < w.size(); ++i)
        if (starts_with(w[i], "UDP")) return send_error("UDP streaming is not supported by this server; stream over TCP");
      if (same(w[1], "AllFrames")) {
        divisor = 1;
      } else if (starts_with(w[1], "FrequencyDivisor:")) {
        divisor = std::max<std::int64_t>(1, std::atoll(w[1].c_str() + 17));
      } else if (starts_with(w[1], "Frequency:")) {
        const double f = std::atof(w[1].c_str() + 10);
        if (!(f > 0)) return send_error("Parse error");
        divisor = std::max<std::int64_t>(1, std::llround(rate_ / f));
      } else {
        return send_error("Parse error");
      }
      const int c = components(w, 2);
      if (c == 0) return send_error("No valid components");
      residual = c == 2;
      streaming = true;
      next_send = Clock::now();
      say("streaming " + clip_name_ + " to " + client.peer() + " at " + std::to_string(rate_ / double(divisor)) + " Hz");
      return;
    }
    send_error("Parse error");
  };

  while (!stop_) {
    auto wait = std::chrono::milliseconds(100);
    if (streaming) {
      const auto until = std::chrono::duration_cast<std::chrono::milliseconds>(next_send - Clock::now());
      wait = std::clamp(until, std::chrono::milliseconds(0), wait);
    }
    const long n = client.receive(buffer, wait);
    if (n == 0) {
      say("client " + client.peer() + " disconnected");
      return;
    }
    if (n > 0) {
      assembler.feed(std::span(buffer.data(), std::size_t(n)));
      while (auto packet = assembler.next()) {
        if (packet->type != std::uint32_t(PacketType::kCommand)) {
          send_error("Parse error");
          continue;
        }
        handle(qtm::packet_text(*packet));
      }
    }
    // Send every frame that is due (a late loop catches up: AllFrames means all of them).
    for (int burst = 0; streaming && Clock::now() >= next_send && burst < 16; ++burst) {
      send_frame(frame);
      ++sent_to_client;
      if (options_.drop_after_frames >= 0 && sent_to_client >= options_.drop_after_frames) {
        say("dropping " + client.peer() + " after " + std::to_string(sent_to_client) + " frames (test hook)");
        return;
      }
      frame += divisor;
      next_send += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(double(divisor) / rate_));
      if (frame >= end_) {
        frame = first_;
        if (!options_.loop) {
          streaming = false;
          client.send_all(qtm::encode_packet(PacketType::kNoMoreData, {}));
          say("clip ended after " + std::to_string(sent_to_client) + " frames to " + client.peer());
        }
      }
    }
  }
}

}  // namespace boneless::mocap
