// One frame of the Elite monitor port (8056): size-prefixed, big-endian, from the network.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/drivers/elite_monitor_frame.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hrcscan::drivers;
  EliteMonitorFrame frame;
  std::string error;
  if (parse_elite_monitor_frame(data, size, frame, error)) {
    if (frame.size != size || size < elite_monitor::kMinimumFrameSize) std::abort();
    for (double v : frame.joints_deg)
      if (!std::isfinite(v)) std::abort();
    for (double v : frame.tcp_mm_rad)
      if (!std::isfinite(v)) std::abort();
    if (frame.has_estop != (size > elite_monitor::kEstopOffset)) std::abort();
    (void)elite_robot_state_name(frame.robot_state);
  } else if (error.empty()) {
    std::abort();
  }
  return 0;
}
