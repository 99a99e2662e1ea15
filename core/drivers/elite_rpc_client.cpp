#include "core/drivers/elite_rpc_client.hpp"

#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>

#include <sys/socket.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <limits>

#include "core/drivers/elite_rpc_reply_scan.hpp"
#include "core/io/printable_text.hpp"

namespace hrcscan::drivers {

void EliteRpcClient::connect(const std::string& address, std::uint16_t port, double timeout_s) {
  socket_ = tcp_connect(address, port, timeout_s);
  framer_.clear();
}

bool EliteRpcClient::send_line(const char* line, std::size_t size, std::string& error) {
  if (!socket_.valid()) {
    error = "command connection is closed";
    return false;
  }
  return send_all(socket_.fd(), line, size, 0.05, error);
}

bool parse_rpc_reply(const std::string& text, RpcReply& reply, std::string& error) {
  if (scan_simple_rpc_reply(text, reply)) return true;  // the per-tick replies, without allocating
  nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) {
    error = "malformed JSON reply: " + printable_excerpt(text, 120);
    return false;
  }
  reply = RpcReply{};
  if (auto id = j.find("id"); id != j.end() && id->is_number_integer()) reply.id = id->get<long>();
  if (auto e = j.find("error"); e != j.end()) {
    reply.ok = false;
    if (e->is_object() && e->contains("message") && (*e)["message"].is_string()) {
      // The peer's text, escaped: it reaches one line of an error message on a terminal.
      reply.error = printable_excerpt((*e)["message"].get<std::string>(), 200);
    } else {
      reply.error = printable_excerpt(e->dump(), 200);
    }
    return true;
  }
  auto r = j.find("result");
  if (r == j.end()) {
    error = "malformed JSON-RPC reply (neither result nor error): " + text.substr(0, 120);
    return false;
  }
  reply.ok = true;
  if (r->is_string()) {
    // The controller encodes results as JSON text inside a string; a bare word stays a string.
    nlohmann::json inner = nlohmann::json::parse(r->get<std::string>(), nullptr, false);
    reply.result = inner.is_discarded() ? *r : std::move(inner);
  } else {
    reply.result = *r;
  }
  return true;
}

EliteRpcClient::ReadStatus EliteRpcClient::read_reply(double timeout_s, RpcReply& reply, std::string& error) {
  if (!socket_.valid()) {
    error = "command connection is closed";
    return ReadStatus::kClosed;
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    std::string why;
    switch (framer_.next(object_, why)) {
      case JsonObjectFramer::Result::kObject:
        if (!parse_rpc_reply(object_, reply, error)) return ReadStatus::kMalformed;
        return ReadStatus::kReply;
      case JsonObjectFramer::Result::kMalformed:
        error = why;
        return ReadStatus::kMalformed;
      case JsonObjectFramer::Result::kIncomplete:
        break;
    }
    const double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    const WaitResult w = wait_readable(socket_.fd(), left > 0.0 ? left : 0.0);
    if (w == WaitResult::kTimeout) {
      // Formatted in place: the control loop polls with a zero timeout every tick, and a
      // caller's persistent `error` then takes the text without allocating.
      char text[96];
      const int m = framer_.buffered() > 0
                        ? std::snprintf(text, sizeof text, "incomplete reply (%zu bytes) within %f s",
                                        framer_.buffered(), timeout_s)
                        : std::snprintf(text, sizeof text, "no reply within %f s", timeout_s);
      error.assign(text, m > 0 ? static_cast<std::size_t>(std::min<int>(m, sizeof text - 1)) : 0);
      return ReadStatus::kTimeout;
    }
    if (w == WaitResult::kError) {
      error = "command connection: poll failed";
      return ReadStatus::kError;
    }
    const ssize_t n = ::recv(socket_.fd(), buffer_, sizeof(buffer_), MSG_DONTWAIT);
    if (n == 0) {
      error = "command connection dropped by the controller";
      socket_.close();  // connected() now says so
      return ReadStatus::kClosed;
    }
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) continue;
      error = errno == ECONNRESET ? "command connection reset by the controller" : errno_message("recv");
      socket_.close();
      return ReadStatus::kClosed;
    }
    framer_.append(buffer_, static_cast<std::size_t>(n));
    // ACK at once: a controller whose TCP uses Nagle's algorithm holds its next reply until
    // the previous one is acknowledged, and a delayed ACK (up to 40 ms on Linux) then turned
    // each round trip of the brake (clear, then TT's state) into ~20 ms on loopback.
    // TCP_QUICKACK is not sticky, so it is set again after every read.
    const int one = 1;
    ::setsockopt(socket_.fd(), IPPROTO_TCP, TCP_QUICKACK, &one, sizeof(one));
  }
}

bool EliteRpcClient::send_request(const char* method, const char* params_json, long& id, std::string& error) {
  id = next_id();
  char line[256];
  const int n = std::snprintf(line, sizeof(line), "{\"jsonrpc\":\"2.0\",\"method\":\"%s\",\"params\":%s,\"id\":%ld}\n",
                              method, params_json, id);
  if (n <= 0 || static_cast<std::size_t>(n) >= sizeof(line)) {
    error = std::string(method) + ": request too long";
    return false;
  }
  return send_line(line, static_cast<std::size_t>(n), error);
}

EliteRpcClient::ReadStatus EliteRpcClient::await_reply(long id, double timeout_s, RpcReply& reply, std::string& error) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    const double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    const ReadStatus status = read_reply(std::max(left, 0.0), reply, error);
    if (status != ReadStatus::kReply) return status;
    if (reply.id == id) return status;
    // A late reply to an earlier request: skip it and keep waiting for ours.
  }
}

nlohmann::json EliteRpcClient::call(const std::string& method, const nlohmann::json& params, double timeout_s) {
  const long id = next_id();
  nlohmann::json request = {{"jsonrpc", "2.0"}, {"method", method}, {"params", params}, {"id", id}};
  if (params.is_null()) request["params"] = nlohmann::json::object();
  const std::string line = request.dump() + "\n";
  std::string error;
  if (!send_line(line.data(), line.size(), error)) throw DriverError(method + ": " + error);
  RpcReply reply;
  if (await_reply(id, timeout_s, reply, error) != ReadStatus::kReply) throw DriverError(method + ": " + error);
  if (!reply.ok) throw DriverError(method + ": controller error: " + reply.error);
  return reply.result;
}

bool rpc_bool(const nlohmann::json& result, const std::string& method) {
  if (result.is_boolean()) return result.get<bool>();
  if (result.is_number()) return result.get<double>() != 0.0;
  throw DriverError(method + ": expected a boolean result, got " + result.dump());
}

long rpc_int(const nlohmann::json& result, const std::string& method) {
  if (result.is_number_unsigned()) {
    if (result.get<std::uint64_t>() <= static_cast<std::uint64_t>(std::numeric_limits<long>::max()))
      return static_cast<long>(result.get<std::uint64_t>());
  } else if (result.is_number_integer()) {
    return result.get<long>();
  } else if (result.is_number_float()) {
    // A whole number within long's range: casting a larger one (4.4e52, found by the
    // scanner-vs-parser fuzz harness) is undefined behaviour.
    const double v = result.get<double>();
    if (std::floor(v) == v && v >= -9.2e18 && v <= 9.2e18) return static_cast<long>(v);
  }
  throw DriverError(method + ": expected an integer result, got " + result.dump());
}

}  // namespace hrcscan::drivers
