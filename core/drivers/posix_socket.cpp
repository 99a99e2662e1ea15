#include "core/drivers/posix_socket.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>

namespace hrcscan::drivers {

Socket& Socket::operator=(Socket&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

void Socket::close() noexcept {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

void Socket::shutdown() noexcept {
  if (fd_ >= 0) ::shutdown(fd_, SHUT_RDWR);
}

std::string errno_message(const char* what) { return std::string(what) + ": " + std::strerror(errno); }

sockaddr_in ipv4_endpoint(const std::string& address, std::uint16_t port) {
  sockaddr_in endpoint{};
  endpoint.sin_family = AF_INET;
  endpoint.sin_port = htons(port);
  if (inet_pton(AF_INET, address.c_str(), &endpoint.sin_addr) != 1) {
    throw DriverError("'" + address + "' is not a numeric IPv4 address");
  }
  return endpoint;
}

std::string endpoint_string(const sockaddr_in& endpoint) {
  char text[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &endpoint.sin_addr, text, sizeof(text));
  return std::string(text) + ":" + std::to_string(ntohs(endpoint.sin_port));
}

namespace {

int poll_timeout_ms(double timeout_s) {
  if (!(timeout_s > 0.0)) return 0;
  return static_cast<int>(std::ceil(timeout_s * 1000.0));
}

Socket make_socket(int type) {
  Socket s(::socket(AF_INET, type | SOCK_CLOEXEC, 0));
  if (!s.valid()) throw DriverError(errno_message("socket"));
  return s;
}

}  // namespace

Socket tcp_connect(const std::string& address, std::uint16_t port, double timeout_s) {
  const sockaddr_in endpoint = ipv4_endpoint(address, port);
  const std::string name = endpoint_string(endpoint);
  Socket s = make_socket(SOCK_STREAM);
  const int flags = fcntl(s.fd(), F_GETFL, 0);
  fcntl(s.fd(), F_SETFL, flags | O_NONBLOCK);
  int rc = ::connect(s.fd(), reinterpret_cast<const sockaddr*>(&endpoint), sizeof(endpoint));
  if (rc != 0 && errno != EINPROGRESS) throw DriverError(errno_message(("connect to " + name).c_str()));
  if (rc != 0) {
    pollfd p{s.fd(), POLLOUT, 0};
    rc = ::poll(&p, 1, poll_timeout_ms(timeout_s));
    if (rc == 0) throw DriverError("connect to " + name + ": no answer within " + std::to_string(timeout_s) + " s");
    if (rc < 0) throw DriverError(errno_message(("connect to " + name).c_str()));
    int so_error = 0;
    socklen_t len = sizeof(so_error);
    getsockopt(s.fd(), SOL_SOCKET, SO_ERROR, &so_error, &len);
    if (so_error != 0) throw DriverError("connect to " + name + ": " + std::strerror(so_error));
  }
  fcntl(s.fd(), F_SETFL, flags);
  const int one = 1;
  setsockopt(s.fd(), IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
  return s;
}

Socket tcp_listen(const std::string& address, std::uint16_t port) {
  const sockaddr_in endpoint = ipv4_endpoint(address, port);
  Socket s = make_socket(SOCK_STREAM);
  const int one = 1;
  setsockopt(s.fd(), SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  if (::bind(s.fd(), reinterpret_cast<const sockaddr*>(&endpoint), sizeof(endpoint)) != 0) {
    throw DriverError(errno_message(("bind " + endpoint_string(endpoint)).c_str()));
  }
  if (::listen(s.fd(), 4) != 0) throw DriverError(errno_message("listen"));
  return s;
}

Socket udp_bind(const std::string& address, std::uint16_t port) {
  const sockaddr_in endpoint = ipv4_endpoint(address, port);
  Socket s = make_socket(SOCK_DGRAM);
  if (::bind(s.fd(), reinterpret_cast<const sockaddr*>(&endpoint), sizeof(endpoint)) != 0) {
    throw DriverError(errno_message(("bind " + endpoint_string(endpoint)).c_str()));
  }
  return s;
}

std::uint16_t local_port(const Socket& socket) {
  sockaddr_in endpoint{};
  socklen_t len = sizeof(endpoint);
  if (getsockname(socket.fd(), reinterpret_cast<sockaddr*>(&endpoint), &len) != 0) {
    throw DriverError(errno_message("getsockname"));
  }
  return ntohs(endpoint.sin_port);
}

WaitResult wait_readable(int fd, double timeout_s) noexcept {
  pollfd p{fd, POLLIN, 0};
  for (;;) {
    const int rc = ::poll(&p, 1, poll_timeout_ms(timeout_s));
    if (rc > 0) return (p.revents & (POLLIN | POLLHUP | POLLERR)) ? WaitResult::kReady : WaitResult::kError;
    if (rc == 0) return WaitResult::kTimeout;
    if (errno != EINTR) return WaitResult::kError;
  }
}

bool send_all(int fd, const void* data, std::size_t size, double timeout_s, std::string& error) {
  const auto* bytes = static_cast<const std::uint8_t*>(data);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (size > 0) {
    const ssize_t n = ::send(fd, bytes, size, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n > 0) {
      bytes += n;
      size -= static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      const double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
      pollfd p{fd, POLLOUT, 0};
      if (left <= 0.0 || ::poll(&p, 1, poll_timeout_ms(left)) <= 0) {
        error = "send: no buffer space within " + std::to_string(timeout_s) + " s";
        return false;
      }
      continue;
    }
    error = (n < 0 && (errno == EPIPE || errno == ECONNRESET)) ? "connection dropped by the peer (send)"
                                                               : errno_message("send");
    return false;
  }
  return true;
}

}  // namespace hrcscan::drivers
