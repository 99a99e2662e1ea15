// The Net F/T's configuration page (netftapi2.xml over HTTP, from the network): the
// XML on its own, and the same bytes as a whole HTTP reply. Errors are one short line.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/drivers/netft_config_page.hpp"

namespace {
void check(bool ok, const hrcscan::drivers::NetFtConfiguration& config, const std::string& error) {
  if (ok) {
    if (!(config.counts_per_force > 0.0) || !std::isfinite(config.counts_per_force) ||
        !(config.counts_per_torque > 0.0) || !std::isfinite(config.counts_per_torque)) {
      std::abort();
    }
  } else if (error.empty() || error.size() > 200) {
    std::abort();
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hrcscan::drivers;
  const std::string text(reinterpret_cast<const char*>(data), size);
  NetFtConfiguration config;
  std::string error;
  check(parse_netft_configuration(text, config, error), config, error);
  NetFtConfiguration from_reply;
  std::string reply_error;
  check(parse_netft_config_reply(text, from_reply, reply_error) == ConfigPageResult::kOk, from_reply, reply_error);
  return 0;
}
