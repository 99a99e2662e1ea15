#include "core/control/stop_retract.hpp"

#include <algorithm>

namespace hrcscan {
namespace {
/// The measured pose is "there" within this of the full retract (m).
constexpr double kArrived_m = 0.0005;
/// Rounding slack of the accumulated distance and time.
constexpr double kEps = 1e-9;
}  // namespace

StopRetract::StopRetract(const SafetyConfig& config) noexcept : config_(config) {}

void StopRetract::begin(const Pose& stop_RB, bool blind) noexcept {
  active_ = true;
  blind_ = blind;
  released_ = false;
  stop_RB_ = stop_RB;
  stop_RB_.q.normalize();
  target_RB_ = stop_RB_;
  back_RB_ = -(stop_RB_.q * Vec3::UnitZ());
  commanded_m_ = 0.0;
  settle_s_ = 0.0;
}

Pose StopRetract::end() const noexcept {
  Pose end = stop_RB_;
  end.p = stop_RB_.p + back_RB_ * config_.retract_max_m;
  return end;
}

void StopRetract::reset() noexcept {
  active_ = blind_ = released_ = false;
  commanded_m_ = settle_s_ = 0.0;
}

const Pose& StopRetract::step(double force_n, const Pose* measured_RB, double dt) noexcept {
  if (!active_) return target_RB_;
  if (!blind_ && force_n < config_.retract_release_force_n) {  // NaN compares false: keeps going
    released_ = true;
    active_ = false;
    return target_RB_;
  }
  if (commanded_m_ >= config_.retract_max_m - kEps) {
    // The full distance is commanded: wait for the robot to get there (hold() would cut a
    // queued retract short), at most retract_settle_s.
    settle_s_ += dt;
    const bool arrived =
        measured_RB && (measured_RB->p - stop_RB_.p).dot(back_RB_) >= config_.retract_max_m - kArrived_m;
    if (arrived || settle_s_ >= config_.retract_settle_s - kEps) active_ = false;
    return target_RB_;
  }
  commanded_m_ = std::min(commanded_m_ + config_.retract_speed_m_per_s * dt, config_.retract_max_m);
  target_RB_.p = stop_RB_.p + back_RB_ * commanded_m_;
  return target_RB_;
}

}  // namespace hrcscan
