#include "core/robot/session.hpp"

#include <cmath>
#include <cstdio>

namespace hrcscan {

Session::Session(RobotInterface& robot, ForceTorqueSensor& ft, HapticDevice& haptic, Clock& clock,
                 HybridController& controller, SessionOptions options)
    : robot_(robot), ft_(ft), haptic_(haptic), clock_(clock), controller_(controller), options_(options) {}

TrustedInputs Session::trusted() const {
  if (robot_failed_) return TrustedInputs::kNone;     // no pose, no way to send a target
  if (ft_failed_) return TrustedInputs::kPose;        // a retract in contact runs blind
  return TrustedInputs::kPoseAndForce;                // the haptic device only
}

void Session::fault(const std::string& device, const ErrorSource& source, double t_s) {
  if (result_.stop == SafetyReason::kOk) {
    result_.stop = SafetyReason::kDriverFault;
    result_.reason = device + ": " + source.last_error() + " (t = " + std::to_string(t_s) + " s)";
    result_.stop_t = t_s;
    result_.stop_figure = safety_reason_name(SafetyReason::kDriverFault);
  }
  controller_.trigger_stop(SafetyReason::kDriverFault, trusted());
}

void Session::record_stop(const ControllerOutput& out, double t_s) {
  if (result_.stop != SafetyReason::kOk || out.safety == SafetyReason::kOk) return;
  result_.stop = out.safety;
  result_.reason = std::string("protective stop: ") + safety_reason_name(out.safety) + " (t = " + std::to_string(t_s) + " s)";
  result_.stop_t = t_s;
  result_.stop_value = out.safety_value;
  result_.stop_figure = safety_reason_name(out.safety);
  if (std::isfinite(out.safety_value)) {
    char buf[64];
    std::snprintf(buf, sizeof buf, " %.4g %s", out.safety_value, safety_value_unit(out.safety));
    result_.stop_figure += buf;
  }
  result_.reason += ": " + result_.stop_figure;
}

bool Session::tick(double t_s) {
  ControllerInput in = have_input_ ? last_input_ : ControllerInput{};
  if (!have_input_) in.tcp_RB.p.setConstant(std::numeric_limits<double>::quiet_NaN());  // no pose measured yet
  in.t = t_s;
  // Every device is read until it fails; a failed one keeps its last reading (and stamp).
  if (!robot_failed_) {
    if (robot_.read_state(state_)) {
      in.tcp_RB = state_.tcp_RB;
      in.tcp_stamp = state_.stamp_s;
    } else {
      robot_failed_ = true;
      fault("robot", robot_, t_s);
    }
  }
  if (!ft_failed_) {
    if (ft_.read(ft_sample_)) {
      in.ft_SS = ft_sample_.wrench_SS;
      in.ft_stamp = ft_sample_.stamp_s;
      in.ft_force_min_SS = ft_sample_.force_min_SS;
      in.ft_force_max_SS = ft_sample_.force_max_SS;
    } else {
      ft_failed_ = true;
      fault("F/T sensor", ft_, t_s);
    }
  }
  if (!haptic_failed_) {
    if (haptic_.read(haptic_reading_)) {
      in.haptic = haptic_reading_.sample;
      in.haptic_stamp = haptic_reading_.stamp_s;
    } else {
      haptic_failed_ = true;
      fault("haptic device", haptic_, t_s);
    }
  }
  const ControllerOutput out = controller_.step(in, options_.period_s);
  record_stop(out, t_s);
  if (out.stop_action == StopAction::kRetract) {
    // Relieve, then hold: the retract's targets go out until the controller holds. On
    // the stop tick the robot first discards what it has queued (the press that caused
    // the stop, behind its command latency), so the retract is the next thing it plays.
    if (!retracting_) robot_.brake();
    if (!robot_.send_target(out.cmd_RB)) {
      robot_failed_ = true;
      fault("robot", robot_, t_s);
      robot_.hold();
    }
  } else if (out.safety != SafetyReason::kOk) {
    if (retracting_) result_.retract_end_t = t_s;
    robot_.hold();
  } else {
    if (out.brake) robot_.brake();
    if (!robot_.send_target(out.cmd_RB)) {
      fault("robot", robot_, t_s);
      robot_.hold();
    }
  }
  retracting_ = out.stop_action == StopAction::kRetract && !robot_failed_;
  if (out.safety != SafetyReason::kOk) {
    result_.stop_action = out.stop_action;
    result_.retract_m = out.retract_m;
  }
  if (std::isfinite(out.force_bound_n) &&
      !(out.force_bound_n <= result_.peak_force_bound_n))  // NaN-safe max
    result_.peak_force_bound_n = out.force_bound_n;
  last_input_ = in;
  have_input_ = true;
  ++result_.ticks;
  if (sink_) sink_->write(in, out);
  if (observer_) observer_(in, out);
  return retracting_ || !(options_.end_on_stop && result_.stop != SafetyReason::kOk);
}

SessionResult Session::run(const std::atomic<bool>* stop_flag) {
  const long n_ticks =
      options_.duration_s > 0.0 ? std::lround(options_.duration_s / options_.period_s) : -1;
  double t = clock_.now();
  const double t0 = t;
  for (long k = 0; n_ticks < 0 || k < n_ticks || retracting_; ++k) {
    // Ctrl-C holds at the next tick, except in a retract: that is finished first (at most
    // retract_max_m at the retract speed, then retract_settle_s), so the probe does not
    // stay pressed with the force that stopped it.
    if (stop_flag && stop_flag->load() && !retracting_) {
      result_.interrupted = true;
      robot_.hold();
      break;
    }
    if (!tick(t)) break;
    t = t0 + static_cast<double>(k + 1) * options_.period_s;
    clock_.sleep_until(t);
  }
  return result_;
}

}  // namespace hrcscan
