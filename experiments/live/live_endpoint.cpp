#include "experiments/live/live_endpoint.hpp"

#include <arpa/inet.h>

#include <algorithm>
#include <cctype>
#include <charconv>

#include "core/io/input_error.hpp"

namespace hrcscan::live {

LiveEndpoint parse_live_endpoint(const std::string& text) {
  const auto colon = text.rfind(':');
  const auto bad = [&](const std::string& why) {
    return InputError("--live " + text, why + " (expected ADDR:PORT, e.g. " + kDefaultLiveEndpoint + ")");
  };
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) throw bad("no address or port");
  LiveEndpoint e;
  e.host = text.substr(0, colon);
  const std::string port = text.substr(colon + 1);
  int value = -1;
  const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), value);
  if (ec != std::errc() || end != port.data() + port.size() || value < 0 || value > 65535)
    throw bad("port '" + port + "' is not a number in 0..65535");
  e.port = value;
  in_addr addr{};
  if (e.host != "localhost" && ::inet_pton(AF_INET, e.host.c_str(), &addr) != 1)
    throw bad("address '" + e.host + "' is not an IPv4 address");
  return e;
}

bool is_loopback(const std::string& host) {
  if (host == "localhost") return true;
  in_addr addr{};
  if (::inet_pton(AF_INET, host.c_str(), &addr) != 1) return false;
  return (ntohl(addr.s_addr) >> 24) == 127;
}

bool host_header_names_us(const std::string& host_header, const std::string& bound_host, int port,
                          const std::string& local_addr) {
  std::string host = host_header;
  std::transform(host.begin(), host.end(), host.begin(), [](unsigned char c) { return std::tolower(c); });
  if (host.empty() || host.front() == '[') return false;  // IPv6: this server listens on IPv4 only
  std::string name = host;
  int host_port = 80;
  if (const auto colon = host.rfind(':'); colon != std::string::npos) {
    name = host.substr(0, colon);
    const std::string digits = host.substr(colon + 1);
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), host_port);
    if (digits.empty() || digits.size() > 5 || ec != std::errc() || end != digits.data() + digits.size()) return false;
  }
  if (host_port != port || name.empty()) return false;
  in_addr addr{};
  const bool literal = ::inet_pton(AF_INET, name.c_str(), &addr) == 1;
  if (name == "localhost") return true;
  if (bound_host == "localhost") return name == "127.0.0.1";
  if (literal && name == bound_host && bound_host != "0.0.0.0") return true;
  return literal && !local_addr.empty() && name == local_addr;
}

}  // namespace hrcscan::live
