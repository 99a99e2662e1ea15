#include "core/drivers/elite_monitor_frame.hpp"

#include <cmath>

#include "core/drivers/byte_order.hpp"

namespace hrcscan::drivers {

bool parse_elite_monitor_frame(const std::uint8_t* data, std::size_t size, EliteMonitorFrame& frame,
                               std::string& error) {
  namespace m = elite_monitor;
  if (size < m::kMinimumFrameSize) {
    error = "monitor frame of " + std::to_string(size) + " bytes is shorter than the " +
            std::to_string(m::kMinimumFrameSize) + " needed";
    return false;
  }
  frame.size = load_be<std::uint32_t>(data + m::kSizeOffset);
  if (frame.size != size) {
    error = "monitor frame size field " + std::to_string(frame.size) + " != " + std::to_string(size) + " bytes read";
    return false;
  }
  frame.timestamp_ms = load_be<std::uint64_t>(data + m::kTimestampOffset);
  for (std::size_t i = 0; i < 6; ++i) {
    frame.joints_deg[i] = load_be_f64(data + m::kJointOffset + 8 * i);
    frame.tcp_mm_rad[i] = load_be_f64(data + m::kTcpPoseOffset + 8 * i);
    if (!std::isfinite(frame.joints_deg[i]) || !std::isfinite(frame.tcp_mm_rad[i])) {
      error = "monitor frame carries a non-finite joint or TCP value";
      return false;
    }
  }
  frame.robot_state = load_be_i32(data + m::kRobotStateOffset);
  frame.servo_ready = load_be_i32(data + m::kServoReadyOffset);
  frame.motor_synced = load_be_i32(data + m::kMotorSyncOffset);
  frame.robot_mode = load_be_i32(data + m::kRobotModeOffset);
  frame.collision = data[m::kCollisionOffset] != 0;
  frame.has_estop = size > m::kEstopOffset;
  frame.estop = frame.has_estop && data[m::kEstopOffset] != 0;
  return true;
}

const char* elite_robot_state_name(std::int32_t state) {
  switch (state) {
    case 0:
      return "stop";
    case 1:
      return "pause";
    case 2:
      return "e-stop";
    case 3:
      return "running";
    case 4:
      return "error";
    case 5:
      return "collision";
    default:
      return "unknown";
  }
}

}  // namespace hrcscan::drivers
