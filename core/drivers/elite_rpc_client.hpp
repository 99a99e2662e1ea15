#pragma once
// JSON-RPC 2.0 over TCP to an Elite EC controller's command port (8055), as
// Elite's public SDK describes it: one JSON object per line each way, one
// reply per request (unless a streaming command was set up without replies);
// a result is a JSON-encoded *string* ("result":"2", "result":"[0.1,...]")
// that is decoded here; an error is {"error":{"message":...}}.

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "core/drivers/json_object_framer.hpp"
#include "core/drivers/posix_socket.hpp"

namespace hrcscan::drivers {

/// One reply from the controller.
struct RpcReply {
  long id = -1;           ///< the request id it answers (-1 if absent)
  bool ok = false;        ///< false: an error reply
  nlohmann::json result;  ///< the decoded result (ok)
  std::string error;      ///< the controller's error message (!ok)
};

class EliteRpcClient {
 public:
  enum class ReadStatus { kReply, kTimeout, kClosed, kMalformed, kError };

  /// Connects to address:port within `timeout_s`. Throws DriverError.
  void connect(const std::string& address, std::uint16_t port, double timeout_s);
  bool connected() const { return socket_.valid(); }
  void close() { socket_.close(); }
  /// Drops whatever has been received but not yet read (after a malformed reply).
  void discard_input() { framer_.clear(); }

  /// Sends a request and waits up to `timeout_s` for its reply. Returns the
  /// decoded result; throws DriverError naming the method on an error reply,
  /// a timeout, a dropped connection or malformed JSON. A reply to another id
  /// (a stale one, even an error) is skipped. For set-up, not the loop.
  nlohmann::json call(const std::string& method, const nlohmann::json& params, double timeout_s);

  /// Sends one pre-formatted request line (ending in '\n') without waiting for
  /// a reply. Returns false with `error` on failure. Does not allocate.
  bool send_line(const char* line, std::size_t size, std::string& error);

  /// Reads one reply, waiting at most `timeout_s` (0: only what has arrived). A dropped
  /// connection (kClosed) is closed here: connected() is false from then on.
  ReadStatus read_reply(double timeout_s, RpcReply& reply, std::string& error);

  /// Sends `method` with `params_json` (a JSON object's text) without waiting;
  /// `id` is the request's id. Returns false with `error` on a send failure.
  bool send_request(const char* method, const char* params_json, long& id, std::string& error);
  /// Waits up to `timeout_s` for the reply to request `id`; replies to other ids
  /// (stale: their requests timed out earlier) are skipped, error replies among
  /// them too. kReply: `reply` is ours (ok or an error reply).
  ReadStatus await_reply(long id, double timeout_s, RpcReply& reply, std::string& error);

  /// The next request id (ids increase from 1).
  long next_id() { return next_id_++; }
  /// The connection's file descriptor (for poll).
  int fd() const { return socket_.fd(); }

 private:
  Socket socket_;
  JsonObjectFramer framer_;
  long next_id_ = 1;
  char buffer_[4096];
  std::string object_;
};

/// Decodes one reply object's text (exposed for tests). Returns false with
/// `error` if it is not a JSON-RPC reply.
bool parse_rpc_reply(const std::string& text, RpcReply& reply, std::string& error);

/// A result read as a boolean: JSON true/false or a number (nonzero = true).
bool rpc_bool(const nlohmann::json& result, const std::string& method);
/// A result read as an integer.
long rpc_int(const nlohmann::json& result, const std::string& method);

}  // namespace hrcscan::drivers
