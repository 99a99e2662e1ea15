#pragma once
// A 1-D world for the stop tests: a position-controlled robot behind a command
// delay above a spring surface, seen by a 1 kHz F/T sensor that reports each
// tick's mean and per-axis extremes. The tool points down (tool Z = −Z of RB);
// pressing reads negative Fz in SS.
//
// Robot: the target sent at tick k becomes due `delay_ticks` ticks later and is
// reached by linear interpolation over the following tick (the simulator's inner
// loop, and an Elite's transparent transmission with its look-ahead). hold()
// drops every queued target and stops where the tool is.

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <string>

#include "controller_fixture.hpp"
#include "core/robot/interfaces.hpp"

namespace hrcscan::test {

class SpringRobotWorld final : public RobotInterface, public ForceTorqueSensor, public HapticDevice, public Clock {
 public:
  // Configuration.
  double stiffness_n_per_m = 20000.0;
  double surface_z0_m = 0.29;          ///< surface height at t = 0 (RB z)
  double surface_speed_m_per_s = 0.0;  ///< the surface moving up (a patient) at this speed
  int delay_ticks = 0;                 ///< extra ticks before a target starts to play
  double period_s = 0.02;
  double fail_ft_at_s = -1.0, fail_robot_at_s = -1.0, fail_haptic_at_s = -1.0;
  double nan_pose_at_s = -1.0;  ///< from then on the robot reports a NaN pose
  /// The operator: clutch held and the haptic tip moving along TB y at this speed
  /// (the paper's R_RB_TB maps TB y to RB z; ×4 scale: −2.5 mm/s pushes down at 10 mm/s).
  bool haptic_button = false;
  double haptic_y_speed_m_per_s = 0.0;

  // Ground truth, recorded at every 1 kHz step.
  double true_peak_n = 0.0;                                    ///< largest true contact force magnitude
  double stop_t_s = std::numeric_limits<double>::quiet_NaN();  ///< set by the test
  double true_peak_after_stop_n = 0.0;
  double first_below_1n_after_stop_s = std::numeric_limits<double>::quiet_NaN();
  double hold_t_s = std::numeric_limits<double>::quiet_NaN();  ///< first hold()
  int targets = 0, holds = 0, targets_after_hold = 0;
  double max_target_step_m = 0.0;  ///< largest |Δ| between consecutive targets after the stop

  explicit SpringRobotWorld(const Pose& start = start_pose()) : z_(start.p.z()), start_(start) {
    from_z_ = to_z_ = z_;
    last_target_z_ = z_;
  }

  double surface_z(double t) const { return surface_z0_m + surface_speed_m_per_s * t; }
  double contact_n(double z, double t) const { return stiffness_n_per_m * std::max(0.0, surface_z(t) - z); }
  double z() const { return z_; }

  // Clock: advancing time runs the robot and the sensor at 1 kHz.
  double now() override { return t_; }
  void sleep_until(double t) override {
    while (t_ < t - 1e-9) step_1ms();
  }

  bool read_state(RobotState& s) override {
    if (fail_robot_at_s >= 0 && t_ >= fail_robot_at_s - 1e-9) {
      error_ = "robot connection dropped";
      return false;
    }
    s.stamp_s = t_;
    s.tcp_RB = start_;
    s.tcp_RB.p.z() = z_;
    if (nan_pose_at_s >= 0 && t_ >= nan_pose_at_s - 1e-9) s.tcp_RB.p.z() = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  bool send_target(const Pose& p) override {
    ++targets;
    if (!std::isnan(hold_t_s)) ++targets_after_hold;
    if (!std::isnan(stop_t_s)) max_target_step_m = std::max(max_target_step_m, std::abs(p.p.z() - last_target_z_));
    last_target_z_ = p.p.z();
    queue_.push_back(p.p.z());
    held_ = false;
    return true;
  }
  void hold() override {
    ++holds;
    if (std::isnan(hold_t_s)) hold_t_s = t_;
    queue_.clear();
    from_z_ = to_z_ = z_;
    held_ = true;
  }
  bool read(FtSample& f) override {
    if (fail_ft_at_s >= 0 && t_ >= fail_ft_at_s - 1e-9) {
      error_ = "F/T stream lost";
      return false;
    }
    f.stamp_s = t_;
    if (records_ == 0) {  // before the first tick: the force now, no extremes
      f.wrench_SS.force = Vec3(0, 0, -contact_n(z_, t_));
      return true;
    }
    f.wrench_SS.force = Vec3(0, 0, -sum_ / records_);
    f.force_min_SS = Vec3(0, 0, -max_);
    f.force_max_SS = Vec3(0, 0, -min_);
    sum_ = 0.0;
    records_ = 0;
    min_ = 1e9;
    max_ = -1e9;
    return true;
  }
  bool read(HapticReading& h) override {
    if (fail_haptic_at_s >= 0 && t_ >= fail_haptic_at_s - 1e-9) {
      error_ = "haptic packets stopped";
      return false;
    }
    h.stamp_s = t_;
    h.sample.button = haptic_button;
    h.sample.p_TB = Vec3(0, haptic_y_speed_m_per_s * t_, 0);
    return true;
  }
  const std::string& last_error() const override { return error_; }

 private:
  void step_1ms() {
    const int per_tick = static_cast<int>(std::lround(period_s / 0.001));
    if (ms_in_tick_ == 0) {  // a new tick: the next due target starts to play
      if (!held_ && static_cast<int>(queue_.size()) > delay_ticks) {
        from_z_ = z_;
        to_z_ = queue_.front();
        queue_.pop_front();
      } else {
        from_z_ = to_z_ = z_;
      }
    }
    ++ms_in_tick_;
    t_ += 0.001;
    z_ = from_z_ + (to_z_ - from_z_) * ms_in_tick_ / per_tick;
    if (ms_in_tick_ == per_tick) ms_in_tick_ = 0;
    const double f = contact_n(z_, t_);
    true_peak_n = std::max(true_peak_n, f);
    if (!std::isnan(stop_t_s) && t_ >= stop_t_s) {
      true_peak_after_stop_n = std::max(true_peak_after_stop_n, f);
      if (std::isnan(first_below_1n_after_stop_s) && f < 1.0) first_below_1n_after_stop_s = t_;
    }
    sum_ += f;
    ++records_;
    min_ = std::min(min_, f);
    max_ = std::max(max_, f);
  }

  double t_ = 0.0;
  double z_;
  Pose start_;
  double from_z_, to_z_, last_target_z_;
  std::deque<double> queue_;
  bool held_ = false;
  int ms_in_tick_ = 0;
  double sum_ = 0.0, min_ = 1e9, max_ = -1e9;
  int records_ = 0;
  std::string error_;
};

}  // namespace hrcscan::test
