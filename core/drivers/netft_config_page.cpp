#include "core/drivers/netft_config_page.hpp"

#include <sys/socket.h>

#include <algorithm>
#include <cerrno>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>

#include "core/drivers/posix_socket.hpp"
#include "core/io/printable_text.hpp"

namespace hrcscan::drivers {

namespace {

/// The trimmed text of the first <tag>...</tag>; false if absent.
bool element_text(const std::string& xml, const std::string& tag, std::string& text) {
  const std::string open = "<" + tag + ">", close = "</" + tag + ">";
  const std::size_t a = xml.find(open);
  if (a == std::string::npos) return false;
  const std::size_t b = xml.find(close, a + open.size());
  if (b == std::string::npos) return false;
  std::size_t lo = a + open.size(), hi = b;
  while (lo < hi && std::isspace(static_cast<unsigned char>(xml[lo]))) ++lo;
  while (hi > lo && std::isspace(static_cast<unsigned char>(xml[hi - 1]))) --hi;
  text = xml.substr(lo, hi - lo);
  return true;
}

bool positive_number(const std::string& xml, const char* tag, double& value, std::string& error) {
  std::string text;
  if (!element_text(xml, tag, text)) {
    error = std::string("no <") + tag + "> element";
    return false;
  }
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(value) || !(value > 0.0)) {
    error = std::string("<") + tag + "> is '" + printable_excerpt(text, 40) + "', expected a positive number";
    return false;
  }
  return true;
}

}  // namespace

bool parse_netft_configuration(const std::string& xml, NetFtConfiguration& out, std::string& error) {
  NetFtConfiguration c;
  if (!positive_number(xml, "cfgcpf", c.counts_per_force, error)) return false;
  if (!positive_number(xml, "cfgcpt", c.counts_per_torque, error)) return false;
  element_text(xml, "scfgfu", c.force_unit);
  element_text(xml, "scfgtu", c.torque_unit);
  out = c;
  return true;
}

ConfigPageResult parse_netft_config_reply(const std::string& reply, NetFtConfiguration& out, std::string& error) {
  if (reply.rfind("HTTP/1.", 0) != 0 || reply.size() < 12) {
    error = "not an HTTP reply: '" + printable_excerpt(reply, 40) + "'";
    return ConfigPageResult::kMalformed;
  }
  const std::string code = reply.substr(9, 3);
  if (code != "200") {
    // The status line up to its end, at most 80 characters of it.
    const std::size_t eol = reply.find_first_of("\r\n", 9);
    const std::size_t length = std::min<std::size_t>(eol == std::string::npos ? 3 : eol - 9, 80);
    error = "HTTP status " + printable_excerpt(std::string_view(reply).substr(9, length), length);
    return ConfigPageResult::kMalformed;
  }
  const std::size_t body = reply.find("\r\n\r\n");
  if (body == std::string::npos) {
    error = "HTTP reply without a header end";
    return ConfigPageResult::kMalformed;
  }
  if (!parse_netft_configuration(reply.substr(body + 4), out, error)) return ConfigPageResult::kMalformed;
  return ConfigPageResult::kOk;
}

ConfigPageResult fetch_netft_configuration(const std::string& address, std::uint16_t port, double timeout_s,
                                           NetFtConfiguration& out, std::string& error) {
  constexpr std::size_t kMaxBytes = 256 * 1024;
  Socket socket;
  try {
    socket = tcp_connect(address, port, timeout_s);
  } catch (const DriverError& e) {
    error = e.what();
    return ConfigPageResult::kNoAnswer;
  }
  const std::string request = "GET /netftapi2.xml HTTP/1.0\r\nHost: " + address + "\r\nConnection: close\r\n\r\n";
  if (!send_all(socket.fd(), request.data(), request.size(), timeout_s, error)) return ConfigPageResult::kNoAnswer;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  std::string reply;
  char chunk[4096];
  for (;;) {
    const double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0.0 || wait_readable(socket.fd(), left) != WaitResult::kReady) {
      if (reply.empty()) {
        error = "no reply within " + std::to_string(timeout_s) + " s";
        return ConfigPageResult::kNoAnswer;
      }
      error = "the reply did not end within " + std::to_string(timeout_s) + " s (" + std::to_string(reply.size()) +
              " bytes)";
      return ConfigPageResult::kMalformed;
    }
    const ssize_t n = ::recv(socket.fd(), chunk, sizeof(chunk), MSG_DONTWAIT);
    if (n == 0) break;  // HTTP/1.0: the body ends with the connection
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) continue;
      if (reply.empty()) {
        error = errno_message("recv");
        return ConfigPageResult::kNoAnswer;
      }
      break;
    }
    reply.append(chunk, static_cast<std::size_t>(n));
    if (reply.size() > kMaxBytes) {
      error = "reply longer than " + std::to_string(kMaxBytes) + " bytes";
      return ConfigPageResult::kMalformed;
    }
  }
  return parse_netft_config_reply(reply, out, error);
}

}  // namespace hrcscan::drivers
