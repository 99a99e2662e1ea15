// The allocation-free reply scanner the control loop uses every tick
// (scan_simple_rpc_reply, elite_rpc_reply_scan.hpp) against the full JSON-RPC parser
// (parse_rpc_reply): whatever the scanner takes, the parser takes too, with the same
// id, the same ok, and the same outcome of every typed read the driver makes of the
// result (a value, or DriverError). What the scanner declines, the parser decides.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>
#include <string_view>

#include "core/drivers/elite_rpc_client.hpp"
#include "core/drivers/elite_rpc_reply_scan.hpp"
#include "core/drivers/posix_socket.hpp"

namespace {

using namespace hrcscan::drivers;

template <class Read>
auto outcome(Read&& read) -> std::optional<decltype(read())> {
  try {
    return read();
  } catch (const DriverError&) {
    return std::nullopt;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  RpcReply scanned;
  if (!scan_simple_rpc_reply(std::string_view(text), scanned)) return 0;
  RpcReply full;
  std::string error;
  if (!parse_rpc_reply(text, full, error)) std::abort();  // the scanner took what the parser refuses
  if (full.ok != scanned.ok || full.id != scanned.id || !scanned.ok) std::abort();
  if (outcome([&] { return rpc_bool(scanned.result, "m"); }) != outcome([&] { return rpc_bool(full.result, "m"); }))
    std::abort();
  // rpc_int refuses a whole float beyond long's range (found by this harness: 4.4e52).
  if (outcome([&] { return rpc_int(scanned.result, "m"); }) != outcome([&] { return rpc_int(full.result, "m"); }))
    std::abort();
  return 0;
}
