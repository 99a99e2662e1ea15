#include "experiments/live/live_endpoint.hpp"

#include <arpa/inet.h>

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

}  // namespace hrcscan::live
