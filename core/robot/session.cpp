#include "core/robot/session.hpp"

#include <cmath>

namespace hrcscan {

Session::Session(RobotInterface& robot, ForceTorqueSensor& ft, HapticDevice& haptic, Clock& clock,
                 HybridController& controller, SessionOptions options)
    : robot_(robot), ft_(ft), haptic_(haptic), clock_(clock), controller_(controller), options_(options) {}

void Session::fault(const std::string& device, const ErrorSource& source, double t_s) {
  if (result_.stop == SafetyReason::kOk) {
    result_.stop = SafetyReason::kDriverFault;
    result_.reason = device + ": " + source.last_error() + " (t = " + std::to_string(t_s) + " s)";
  }
  controller_.trigger_stop(SafetyReason::kDriverFault);
}

bool Session::tick(double t_s) {
  bool ok = true;
  if (!robot_.read_state(state_)) {
    fault("robot", robot_, t_s);
    ok = false;
  }
  if (ok && !ft_.read(ft_sample_)) {
    fault("F/T sensor", ft_, t_s);
    ok = false;
  }
  if (ok && !haptic_.read(haptic_reading_)) {
    fault("haptic device", haptic_, t_s);
    ok = false;
  }
  ControllerInput in = have_input_ ? last_input_ : ControllerInput{};
  in.t = t_s;
  if (ok) {
    in.tcp_RB = state_.tcp_RB;
    in.tcp_stamp = state_.stamp_s;
    in.ft_SS = ft_sample_.wrench_SS;
    in.ft_stamp = ft_sample_.stamp_s;
    in.ft_force_min_SS = ft_sample_.force_min_SS;
    in.ft_force_max_SS = ft_sample_.force_max_SS;
    in.haptic = haptic_reading_.sample;
    in.haptic_stamp = haptic_reading_.stamp_s;
  }
  const ControllerOutput out = controller_.step(in, options_.period_s);
  if (out.safety != SafetyReason::kOk) {
    if (result_.stop == SafetyReason::kOk) {
      result_.stop = out.safety;
      result_.reason = std::string("protective stop: ") + safety_reason_name(out.safety) +
                       " (t = " + std::to_string(t_s) + " s)";
    }
    robot_.hold();
  } else {
    if (out.brake) robot_.brake();
    if (!robot_.send_target(out.cmd_RB)) {
      fault("robot", robot_, t_s);
      robot_.hold();
    }
  }
  last_input_ = in;
  have_input_ = true;
  ++result_.ticks;
  if (sink_) sink_->write(in, out);
  if (observer_) observer_(in, out);
  return !(options_.end_on_stop && result_.stop != SafetyReason::kOk);
}

SessionResult Session::run(const std::atomic<bool>* stop_flag) {
  const long n_ticks =
      options_.duration_s > 0.0 ? std::lround(options_.duration_s / options_.period_s) : -1;
  double t = clock_.now();
  const double t0 = t;
  for (long k = 0; n_ticks < 0 || k < n_ticks; ++k) {
    if (stop_flag && stop_flag->load()) {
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
