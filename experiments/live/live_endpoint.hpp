#pragma once
// Where the live view listens: `--live ADDR:PORT` (IPv4 address or "localhost";
// port 0 picks a free one), and whether that address is the loopback.

#include <string>

namespace hrcscan::live {

inline constexpr const char* kDefaultLiveEndpoint = "127.0.0.1:8088";

struct LiveEndpoint {
  std::string host = "127.0.0.1";
  int port = 8088;
  std::string text() const { return host + ":" + std::to_string(port); }
};

/// Parses "ADDR:PORT". Throws InputError naming `--live` and the text otherwise.
LiveEndpoint parse_live_endpoint(const std::string& text);

/// 127.0.0.0/8 or "localhost".
bool is_loopback(const std::string& host);

}  // namespace hrcscan::live
