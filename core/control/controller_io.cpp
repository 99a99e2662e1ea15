#include "core/control/controller_io.hpp"

#include <cstring>

namespace hrcscan {
namespace {
constexpr const char* kNames[] = {
    "ok",
    "force_limit",
    "tilt_limit",
    "translation_step",
    "rotation_step",
    "workspace",
    "ft_invalid",
    "ft_stale",
    "pose_invalid",
    "pose_stale",
    "haptic_invalid",
    "haptic_stale",
    "time_not_increasing",
    "driver_fault",
    "force_limit_raw",
    "tick_overrun",
    "watchdog",
    "log_failure",
};
constexpr std::size_t kCount = sizeof(kNames) / sizeof(kNames[0]);
}  // namespace

const char* safety_value_unit(SafetyReason reason) {
  switch (reason) {
    case SafetyReason::kForceLimit:
    case SafetyReason::kForceLimitRaw:
      return "N";
    case SafetyReason::kTiltLimit:
    case SafetyReason::kRotationStep:
      return "rad";
    case SafetyReason::kTranslationStep:
    case SafetyReason::kWorkspace:
      return "m";
    case SafetyReason::kFtStale:
    case SafetyReason::kPoseStale:
    case SafetyReason::kHapticStale:
    case SafetyReason::kTimeNotIncreasing:
    case SafetyReason::kTickOverrun:
    case SafetyReason::kWatchdog:
      return "s";
    default:
      return "";
  }
}

const char* stop_action_name(StopAction action) {
  switch (action) {
    case StopAction::kRetract:
      return "retract";
    case StopAction::kHold:
      return "hold";
    default:
      return "none";
  }
}

const char* safety_reason_name(SafetyReason reason) {
  const auto i = static_cast<std::size_t>(reason);
  return i < kCount ? kNames[i] : "unknown";
}

bool parse_safety_reason(const char* name, SafetyReason& reason) {
  for (std::size_t i = 0; i < kCount; ++i)
    if (std::strcmp(name, kNames[i]) == 0) {
      reason = static_cast<SafetyReason>(i);
      return true;
    }
  return false;
}

}  // namespace hrcscan
