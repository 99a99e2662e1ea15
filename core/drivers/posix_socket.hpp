#pragma once
// The few POSIX socket operations the drivers and emulators need, with
// timeouts everywhere. Addresses are numeric IPv4 only: a driver binds and
// connects to exactly the configured address, never to a looked-up name.

#include <netinet/in.h>

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "core/io/errors.hpp"

namespace hrcscan::drivers {

// DriverError (a device at set-up): core/io/errors.hpp, with the rest of the error family.

/// Owns one file descriptor; closes it on destruction. Move-only.
class Socket {
 public:
  Socket() = default;
  explicit Socket(int fd) noexcept : fd_(fd) {}
  ~Socket() { close(); }
  Socket(Socket&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }
  Socket& operator=(Socket&& other) noexcept;
  Socket(const Socket&) = delete;
  Socket& operator=(const Socket&) = delete;

  int fd() const noexcept { return fd_; }
  bool valid() const noexcept { return fd_ >= 0; }
  void close() noexcept;
  /// shutdown(2) both directions: wakes a thread blocked on the socket.
  void shutdown() noexcept;

 private:
  int fd_ = -1;
};

/// "a.b.c.d" and a port into a sockaddr_in. Throws DriverError naming the text if it is not numeric IPv4.
sockaddr_in ipv4_endpoint(const std::string& address, std::uint16_t port);
/// "a.b.c.d:port" of an endpoint.
std::string endpoint_string(const sockaddr_in& endpoint);

/// Connects a TCP socket (TCP_NODELAY on) within `timeout_s`. Throws DriverError with the reason.
Socket tcp_connect(const std::string& address, std::uint16_t port, double timeout_s);
/// A listening TCP socket on address:port (0: an ephemeral port). Throws DriverError.
Socket tcp_listen(const std::string& address, std::uint16_t port);
/// A UDP socket bound to address:port (0: an ephemeral port). Throws DriverError.
Socket udp_bind(const std::string& address, std::uint16_t port);
/// The local port a socket is bound to.
std::uint16_t local_port(const Socket& socket);

enum class WaitResult { kReady, kTimeout, kError };
/// Waits until `fd` is readable (or has hung up) for at most `timeout_s` (0: poll once).
WaitResult wait_readable(int fd, double timeout_s) noexcept;

/// Sends all bytes on a connected stream socket, waiting at most `timeout_s`
/// for buffer space. No SIGPIPE. Returns false and fills `error` on failure.
bool send_all(int fd, const void* data, std::size_t size, double timeout_s, std::string& error);

/// "what: strerror(errno)".
std::string errno_message(const char* what);

}  // namespace hrcscan::drivers
