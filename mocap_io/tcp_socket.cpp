// POSIX TCP for the live input (see tcp_socket.h).
#include "mocap_io/tcp_socket.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "core/error.h"

namespace boneless::mocap {
namespace {

std::string system_reason(int err) { return std::strerror(err); }

int remaining_ms(std::chrono::steady_clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
  return left.count() > 0 ? int(left.count()) : 0;
}

}  // namespace

TcpSocket& TcpSocket::operator=(TcpSocket&& o) noexcept {
  if (this != &o) {
    close();
    fd_ = o.fd_;
    peer_ = std::move(o.peer_);
    o.fd_ = -1;
  }
  return *this;
}

TcpSocket TcpSocket::connect(const std::string& host, int port, std::chrono::milliseconds timeout) {
  const std::string peer = host + ":" + std::to_string(port);
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  const int gai = ::getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &found);
  if (gai != 0) throw InputError(peer, "", std::string("cannot resolve the host: ") + ::gai_strerror(gai));
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::string last = "no address";
  for (addrinfo* a = found; a; a = a->ai_next) {
    int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC | SOCK_NONBLOCK, a->ai_protocol);
    if (fd < 0) {
      last = system_reason(errno);
      continue;
    }
    int rc = ::connect(fd, a->ai_addr, a->ai_addrlen);
    if (rc != 0 && errno == EINPROGRESS) {
      pollfd p{fd, POLLOUT, 0};
      rc = ::poll(&p, 1, remaining_ms(deadline));
      if (rc == 1) {
        int err = 0;
        socklen_t len = sizeof err;
        ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len);
        rc = err == 0 ? 0 : -1;
        if (err) errno = err;
      } else {
        if (rc == 0) errno = ETIMEDOUT;  // poll < 0 keeps its own errno
        rc = -1;
      }
    }
    if (rc == 0) {
      // Back to blocking: receive() polls with its own timeout.
      ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
      int one = 1;
      ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);  // small frames, low latency
      ::freeaddrinfo(found);
      return TcpSocket(fd, peer);
    }
    last = system_reason(errno);
    ::close(fd);
  }
  ::freeaddrinfo(found);
  throw InputError(peer, "", "cannot connect: " + last);
}

void TcpSocket::send_all(std::span<const std::uint8_t> bytes) {
  std::size_t sent = 0;
  while (sent < bytes.size()) {
    const ssize_t n = ::send(fd_, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(peer_, "", "connection lost while sending: " + system_reason(errno));
    }
    sent += std::size_t(n);
  }
}

long TcpSocket::receive(std::span<std::uint8_t> out, std::chrono::milliseconds timeout) {
  if (fd_ < 0) return 0;
  pollfd p{fd_, POLLIN, 0};
  int rc;
  do rc = ::poll(&p, 1, int(timeout.count()));
  while (rc < 0 && errno == EINTR);
  if (rc == 0) return -1;
  if (rc < 0) throw InputError(peer_, "", "cannot wait for data: " + system_reason(errno));
  ssize_t n;
  do n = ::recv(fd_, out.data(), out.size(), 0);
  while (n < 0 && errno == EINTR);
  if (n < 0) {
    if (errno == ECONNRESET || errno == ENOTCONN || errno == EPIPE) return 0;  // the peer is gone
    throw InputError(peer_, "", "cannot read: " + system_reason(errno));
  }
  return long(n);
}

void TcpSocket::shutdown() {
  if (fd_ >= 0) ::shutdown(fd_, SHUT_RDWR);
}

void TcpSocket::close() {
  if (fd_ >= 0) {
    ::shutdown(fd_, SHUT_RDWR);
    ::close(fd_);
    fd_ = -1;
  }
}

TcpListener::TcpListener(int port) {
  const std::string where = "127.0.0.1:" + std::to_string(port);
  fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw InputError(where, "", "cannot open a socket: " + system_reason(errno));
  int one = 1;
  ::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(std::uint16_t(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 || ::listen(fd_, 4) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    throw InputError(where, "", "cannot listen: " + system_reason(err));
  }
  socklen_t len = sizeof addr;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&addr), &len);
  port_ = ntohs(addr.sin_port);
}

TcpListener::~TcpListener() {
  if (fd_ >= 0) ::close(fd_);
}

TcpSocket TcpListener::accept(std::chrono::milliseconds timeout) {
  if (fd_ < 0) return {};
  pollfd p{fd_, POLLIN, 0};
  int rc;
  do rc = ::poll(&p, 1, int(timeout.count()));
  while (rc < 0 && errno == EINTR);
  if (rc != 1 || !(p.revents & POLLIN)) return {};
  sockaddr_in peer{};
  socklen_t len = sizeof peer;
  const int fd = ::accept4(fd_, reinterpret_cast<sockaddr*>(&peer), &len, SOCK_CLOEXEC);
  if (fd < 0) return {};
  int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  char text[INET_ADDRSTRLEN] = "?";
  ::inet_ntop(AF_INET, &peer.sin_addr, text, sizeof text);
  return TcpSocket(fd, std::string(text) + ":" + std::to_string(ntohs(peer.sin_port)));
}

void TcpListener::shutdown() {
  if (fd_ >= 0) ::shutdown(fd_, SHUT_RDWR);
}

void parse_host_port(const std::string& text, int default_port, std::string& host, int& port) {
  port = default_port;
  host = text;
  std::string port_text;
  bool has_port = false;
  if (!text.empty() && text.front() == '[') {  // [v6 address] or [v6 address]:port
    const std::size_t close = text.find(']');
    if (close == std::string::npos) throw InputError("--live", "", "\"" + text + "\": '[' without ']'");
    host = text.substr(1, close - 1);
    if (close + 1 < text.size()) {
      if (text[close + 1] != ':') throw InputError("--live", "", "\"" + text + "\": expected ':' after ']'");
      port_text = text.substr(close + 2);
      has_port = true;
    }
  } else if (const std::size_t colon = text.find(':'); colon != std::string::npos && colon == text.rfind(':')) {
    host = text.substr(0, colon);  // one colon: host:port (several: a bare v6 address)
    port_text = text.substr(colon + 1);
    has_port = true;
  }
  if (host.empty()) throw InputError("--live", "", "\"" + text + "\" names no host");
  if (has_port) {
    char* end = nullptr;
    const long p = std::strtol(port_text.c_str(), &end, 10);
    if (port_text.empty() || *end != '\0' || p < 1 || p > 65535)
      throw InputError("--live", "", "\"" + text + "\": port \"" + port_text + "\" is not in 1..65535");
    port = int(p);
  }
}

}  // namespace boneless::mocap
