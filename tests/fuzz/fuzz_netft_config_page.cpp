// The Net F/T's configuration page (netftapi2.xml over HTTP, from the network).
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/drivers/netft_config_page.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hrcscan::drivers;
  const std::string xml(reinterpret_cast<const char*>(data), size);
  NetFtConfiguration config;
  std::string error;
  if (parse_netft_configuration(xml, config, error)) {
    if (!(config.counts_per_force > 0.0) || !std::isfinite(config.counts_per_force) ||
        !(config.counts_per_torque > 0.0) || !std::isfinite(config.counts_per_torque)) {
      std::abort();
    }
  } else if (error.empty()) {
    std::abort();
  }
  return 0;
}
