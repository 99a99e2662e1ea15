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

/// Whether a request's Host header names this server, the guard against DNS rebinding
/// (a page of a site whose name the attacker resolves to this address): the name must be
/// "localhost", the bound address (127.0.0.1 for "localhost") or `local_addr` (the IPv4
/// address the client connected to, an address no attacker's name can stand for), and
/// the port `port` (no port: 80). Case-insensitive; anything else, an IPv6 literal or an
/// empty header included, is false.
bool host_header_names_us(const std::string& host_header, const std::string& bound_host, int port,
                          const std::string& local_addr);

}  // namespace hrcscan::live
