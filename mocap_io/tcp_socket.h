// A small RAII wrapper over POSIX TCP sockets for the live marker input: connect with a timeout,
// listen on loopback, send everything, receive with a timeout. Errors throw InputError naming the
// peer ("host:port") and the system's reason; a peer that closes the connection is reported by
// receive() returning 0 bytes, never by an exception.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace boneless::mocap {

class TcpSocket {
 public:
  TcpSocket() = default;
  explicit TcpSocket(int fd, std::string peer) : fd_(fd), peer_(std::move(peer)) {}
  ~TcpSocket() { close(); }
  TcpSocket(TcpSocket&& o) noexcept : fd_(o.fd_), peer_(std::move(o.peer_)) { o.fd_ = -1; }
  TcpSocket& operator=(TcpSocket&& o) noexcept;
  TcpSocket(const TcpSocket&) = delete;
  TcpSocket& operator=(const TcpSocket&) = delete;

  // Connects to host:port (a name or a numeric address), giving up after `timeout`.
  static TcpSocket connect(const std::string& host, int port, std::chrono::milliseconds timeout);

  bool is_open() const { return fd_ >= 0; }
  const std::string& peer() const { return peer_; }
  // Sends every byte (retrying short writes); throws when the peer is gone. Never raises SIGPIPE.
  void send_all(std::span<const std::uint8_t> bytes);
  // Waits up to `timeout` for data and reads what is there (at most out.size() bytes).
  // Returns the byte count, 0 when the peer closed the connection, -1 on timeout.
  long receive(std::span<std::uint8_t> out, std::chrono::milliseconds timeout);
  // Shuts both directions down (wakes a thread blocked in receive) and closes the descriptor.
  void close();
  // Shuts down without closing (safe from another thread while one is in receive()).
  void shutdown();

 private:
  int fd_ = -1;
  std::string peer_;
};

// A listening socket on 127.0.0.1 (loopback only: the replay server is a test and demo tool).
class TcpListener {
 public:
  // port 0 picks a free port (see port()). Throws InputError when the port is taken.
  explicit TcpListener(int port);
  ~TcpListener();
  TcpListener(const TcpListener&) = delete;
  TcpListener& operator=(const TcpListener&) = delete;
  int port() const { return port_; }
  // Waits up to `timeout` for a client; an unopened socket on timeout or after shutdown().
  TcpSocket accept(std::chrono::milliseconds timeout);
  // Wakes a thread blocked in accept() and makes later accepts fail.
  void shutdown();

 private:
  int fd_ = -1;
  int port_ = 0;
};

// "host", "host:port", "[v6]:port" -> host and port (default_port when none). Throws InputError
// naming `--live` for an empty host or a port outside 1..65535.
void parse_host_port(const std::string& text, int default_port, std::string& host, int& port);

}  // namespace boneless::mocap
