// Live QTM RT marker input (see live_marker_stream.h).
#include "mocap_io/live_marker_stream.h"

#include <cmath>
#include <limits>

#include "core/error.h"

namespace boneless::mocap {

using Clock = std::chrono::steady_clock;

struct LiveMarkerStream::Session {
  TcpSocket socket;
  qtm::PacketAssembler assembler;
  std::vector<std::uint8_t> buffer = std::vector<std::uint8_t>(64 * 1024);
  qtm::Parameters3d parameters;
  explicit Session(TcpSocket s) : socket(std::move(s)), assembler(socket.peer()) {}

  // The next packet that is not an event, waiting until `deadline`.
  qtm::Packet next_reply(Clock::time_point deadline, const char* waiting_for) {
    while (true) {
      while (auto p = assembler.next())
        if (p->type != std::uint32_t(qtm::PacketType::kEvent)) return std::move(*p);
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
      if (left.count() <= 0) throw InputError(socket.peer(), "", std::string("no answer while waiting for ") + waiting_for);
      const long n = socket.receive(buffer, left);
      if (n == 0) throw InputError(socket.peer(), "", std::string("the server closed the connection while we waited for ") + waiting_for);
      if (n > 0) assembler.feed(std::span(buffer.data(), std::size_t(n)));
    }
  }
  void command(const std::string& text) { socket.send_all(qtm::encode_text_packet(qtm::PacketType::kCommand, text)); }
};

LiveMarkerStream::LiveMarkerStream(std::string host, int port, LiveOptions options)
    : host_(std::move(host)), port_(port), options_(options), source_(host_ + ":" + std::to_string(port)) {
  session_ = open_session();
  labels_ = session_->parameters.labels;
  rate_ = session_->parameters.frequency;
  axis_upwards_ = session_->parameters.axis_upwards;
  thread_ = std::thread([this] { receive_loop(); });
}

LiveMarkerStream::~LiveMarkerStream() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  if (thread_.joinable()) thread_.join();
}

std::unique_ptr<LiveMarkerStream::Session> LiveMarkerStream::open_session() {
  auto s = std::make_unique<Session>(TcpSocket::connect(host_, port_, options_.connect_timeout));
  const auto deadline = Clock::now() + options_.connect_timeout;
  auto refuse = [&](const qtm::Packet& p, const std::string& what) {
    throw InputError(source_, what,
                     std::string("the server answered with a ") + qtm::packet_type_name(p.type) + " packet: \"" + qtm::packet_text(p) + "\"");
  };
  qtm::Packet hello = s->next_reply(deadline, "the server's greeting");
  if (hello.type != std::uint32_t(qtm::PacketType::kCommand)) refuse(hello, "greeting");
  const std::string version = std::to_string(qtm::kVersionMajor) + "." + std::to_string(qtm::kVersionMinor);
  s->command("Version " + version);
  qtm::Packet v = s->next_reply(deadline, "the version answer");
  if (v.type != std::uint32_t(qtm::PacketType::kCommand) || qtm::packet_text(v).rfind("Version set to", 0) != 0)
    throw InputError(source_, "version negotiation", "the server refuses protocol version " + version + ": \"" + qtm::packet_text(v) + "\"");
  s->command("GetParameters General 3D");
  qtm::Packet xml = s->next_reply(deadline, "the 3D parameters");
  if (xml.type != std::uint32_t(qtm::PacketType::kXml)) refuse(xml, "GetParameters General 3D");
  s->parameters = qtm::decode_parameters_xml(qtm::packet_text(xml), source_);
  if (s->parameters.labels.empty())
    throw InputError(source_, "GetParameters 3D", "the server sends no labelled 3D markers (label the markers in QTM's AIM model)");
  s->command("StreamFrames AllFrames 3DRes");
  return s;
}

std::int64_t LiveMarkerStream::frame_count() const {
  return options_.frames >= 0 ? options_.frames : std::numeric_limits<std::int64_t>::max();
}

LiveStats LiveMarkerStream::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

void LiveMarkerStream::receive_loop() {
  auto fail = [&](std::string why) {
    std::lock_guard lock(mutex_);
    failure_ = std::move(why);
    arrived_.notify_all();
  };
  auto stopping = [&] {
    std::lock_guard lock(mutex_);
    return stopping_;
  };
  while (!stopping()) {
    bool lost = false;
    try {
      const long n = session_->socket.receive(session_->buffer, std::chrono::milliseconds(100));
      if (n < 0) continue;
      if (n == 0) lost = true;
      else session_->assembler.feed(std::span(session_->buffer.data(), std::size_t(n)));
      while (auto p = session_->assembler.next()) {
        if (p->type == std::uint32_t(qtm::PacketType::kData)) {
          qtm::Frame3d frame = qtm::decode_data_3d(*p, source_);
          if (frame.positions.size() != labels_.size())
            throw InputError(source_, "frame " + std::to_string(frame.frame_number),
                             std::to_string(frame.positions.size()) + " markers in the frame, " + std::to_string(labels_.size()) + " labels");
          std::lock_guard lock(mutex_);
          ++stats_.received;
          if (newest_) ++stats_.dropped;  // the player was busy: keep only the newest
          newest_ = std::move(frame);
          newest_arrival_ = Clock::now();
          arrived_.notify_all();
        } else if (p->type == std::uint32_t(qtm::PacketType::kNoMoreData)) {
          return fail("the server has no more data (its clip ended)");
        } else if (p->type == std::uint32_t(qtm::PacketType::kError)) {
          return fail("the server reported an error: \"" + qtm::packet_text(*p) + "\"");
        }  // events, command answers and XML while streaming carry nothing we need
      }
    } catch (const InputError& e) {
      return fail(e.reason().empty() ? e.what() : (e.where().empty() ? e.reason() : e.where() + ": " + e.reason()));
    }
    if (!lost) continue;
    // Connection lost: reconnect, or give up after reconnect_for.
    const auto deadline = Clock::now() + options_.reconnect_for;
    std::string last = "the server closed the connection";
    bool restored = false;
    while (!stopping() && Clock::now() < deadline) {
      try {
        auto s = open_session();
        if (s->parameters.labels != labels_) return fail("the server's marker labels changed after reconnecting");
        session_ = std::move(s);
        std::lock_guard lock(mutex_);
        ++stats_.reconnects;
        restored = true;
        break;
      } catch (const InputError& e) {
        last = e.reason();
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
      }
    }
    if (!restored && !stopping())
      return fail("connection lost and not restored within " +
                  std::to_string(options_.reconnect_for.count() / 1000.0).substr(0, 4) + " s (" + last + ")");
  }
}

void LiveMarkerStream::read(std::int64_t frame, MarkerFrame& out) {
  std::unique_lock lock(mutex_);
  arrived_.wait_for(lock, options_.frame_timeout, [&] { return newest_ || failure_ || stopping_; });
  const std::string where = "frame " + std::to_string(frame);
  if (!newest_) {
    if (failure_) throw InputError(source_, where, *failure_);
    throw InputError(source_, where,
                     "no frame arrived for " + std::to_string(options_.frame_timeout.count() / 1000.0).substr(0, 4) + " s");
  }
  qtm::Frame3d f = std::move(*newest_);
  newest_.reset();
  const auto arrival = newest_arrival_;
  ++stats_.delivered;
  stats_.wait_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - arrival).count());
  lock.unlock();

  if (!first_timestamp_) first_timestamp_ = f.timestamp_us;
  out.time = double(std::int64_t(f.timestamp_us - *first_timestamp_)) * 1e-6;
  out.positions.resize(f.positions.size());
  out.valid.resize(f.positions.size());
  for (std::size_t m = 0; m < f.positions.size(); ++m) {
    const Vec3f& p = f.positions[m];
    const bool seen = std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()) &&
                      (f.residuals.empty() || f.residuals[m] >= 0.0f);
    out.valid[m] = seen ? 1 : 0;
    out.positions[m] = seen ? p : Vec3f::Zero();
  }
  last_number_ = f.frame_number;
  last_arrival_ = arrival;
}

}  // namespace boneless::mocap
