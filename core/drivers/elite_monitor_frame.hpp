#pragma once
// The frame an Elite EC controller pushes on its monitor port (8056) every
// 8 ms, as Elite's public SDK lays it out. Big-endian; the first field is the
// frame's total size in bytes. Fields used here (byte offsets):
//
//   0   uint32    MessageSize (bytes, including this field)
//   4   uint64    TimeStamp (ms)
//   12  uint8     autorun_cycleMode
//   13  double[8] machinePos: joint positions (deg; EC6x uses the first 6)
//   77  double[6] machinePose: TCP pose in the base frame (x,y,z mm; rx,ry,rz rad)
//   125 double[6] machineUserPose
//   173 double[8] torque
//   237 int32     robotState (0 stop, 1 pause, 2 e-stop, 3 running, 4 error, 5 collision)
//   241 int32     servoReady (1 = servo on)
//   245 int32     can_motor_run (1 = encoders synchronised)
//   249 int32[8]  motor_speed
//   281 int32     robotMode (0 teach, 1 play, 2 remote)
//   285 ...       analog/digital I/O (3 + 5 doubles, 2 uint64)
//   365 uint8     collision (1 = collision alarm)
//   366 double[6] machineFlangePose, 414 double[6] machineUserFlangePose
//   462 uint8     emergencyStopState (firmware whose frames reach 463 bytes)
//   463 ...       tcp_speed, joint_speed[8], tcpacc, jointacc[8]: 607 bytes in all
//
// Everything after the last field used is skipped by the size, so newer
// firmware with longer frames still parses.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace hrcscan::drivers {

namespace elite_monitor {
inline constexpr std::size_t kSizeOffset = 0;
inline constexpr std::size_t kTimestampOffset = 4;
inline constexpr std::size_t kJointOffset = 13;
inline constexpr std::size_t kTcpPoseOffset = 77;
inline constexpr std::size_t kRobotStateOffset = 237;
inline constexpr std::size_t kServoReadyOffset = 241;
inline constexpr std::size_t kMotorSyncOffset = 245;
inline constexpr std::size_t kRobotModeOffset = 281;
inline constexpr std::size_t kCollisionOffset = 365;
inline constexpr std::size_t kEstopOffset = 462;
/// The shortest frame carrying every field parsed except the e-stop flag.
inline constexpr std::size_t kMinimumFrameSize = 366;
/// The frame size of the SDK's newest layout (through jointacc).
inline constexpr std::size_t kKnownFrameSize = 607;
/// Larger frames are rejected as garbage (a desynchronised stream).
inline constexpr std::size_t kMaximumFrameSize = 65536;
}  // namespace elite_monitor

/// The fields of one monitor frame, in the controller's units.
struct EliteMonitorFrame {
  std::uint32_t size = 0;
  std::uint64_t timestamp_ms = 0;
  std::array<double, 6> joints_deg{};
  std::array<double, 6> tcp_mm_rad{};  ///< x, y, z (mm), rx, ry, rz (rad)
  std::int32_t robot_state = 0;
  std::int32_t servo_ready = 0;
  std::int32_t motor_synced = 0;
  std::int32_t robot_mode = 0;
  bool collision = false;
  bool has_estop = false;  ///< the frame is long enough to carry emergencyStopState
  bool estop = false;
};

/// Parses one whole frame (`size` bytes, size >= kMinimumFrameSize). Returns
/// false with `error` if the size field disagrees or a value is not finite.
bool parse_elite_monitor_frame(const std::uint8_t* data, std::size_t size, EliteMonitorFrame& frame,
                               std::string& error);

/// The name of a robotState value ("stop", "pause", "e-stop", "running", "error", "collision").
const char* elite_robot_state_name(std::int32_t state);

}  // namespace hrcscan::drivers
