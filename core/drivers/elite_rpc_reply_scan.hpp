#pragma once
// The reply the control loop reads every tick — the controller's answer to a
// streamed TT target or state poll, e.g. {"id":42,"jsonrpc":"2.0","result":"true"}
// — decoded without a heap allocation, so that a deploy tick allocates nothing.
// Only a flat object of "jsonrpc" (a string), "id" (an integer) and "result"
// (true, false, a JSON number, or a string holding exactly one of those, as the
// controller sends) is taken; anything else (an error reply, nested results,
// escapes, duplicate or unknown keys) returns false and parse_rpc_reply's full
// JSON parser decides, with the same outcome for what both accept.

#include <string_view>

#include "core/drivers/elite_rpc_client.hpp"

namespace hrcscan::drivers {

/// True (and `reply` set: ok, id, a scalar result, no error) for a simple success reply.
bool scan_simple_rpc_reply(std::string_view text, RpcReply& reply) noexcept;

}  // namespace hrcscan::drivers
