// A reply object from the Elite command port (8055), as the framer cuts it: the
// JSON-RPC decoding, then the typed reads the driver makes of a result.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/drivers/elite_rpc_client.hpp"
#include "core/drivers/posix_socket.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hrcscan::drivers;
  const std::string text(reinterpret_cast<const char*>(data), size);
  RpcReply reply;
  std::string error;
  if (!parse_rpc_reply(text, reply, error)) {
    if (error.empty()) std::abort();
    return 0;
  }
  if (!reply.ok) return 0;
  // The driver's typed reads: a value, or DriverError naming the method; nothing else.
  try {
    (void)rpc_bool(reply.result, "m");
  } catch (const DriverError&) {
  }
  try {
    (void)rpc_int(reply.result, "m");
  } catch (const DriverError&) {
  }
  return 0;
}
