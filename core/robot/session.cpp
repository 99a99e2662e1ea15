#include "core/robot/session.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/io/input_error.hpp"

namespace hrcscan {

Session::Session(RobotInterface& robot, ForceTorqueSensor& ft, HapticDevice& haptic, Clock& clock,
                 HybridController& controller, SessionOptions options)
    : robot_(robot), ft_(ft), haptic_(haptic), clock_(clock), controller_(controller), options_(std::move(options)) {
  options_.validate("Session");
}

void SessionOptions::validate(const std::string& where) const {
  if (!(std::isfinite(period_s) && period_s > 0.0))
    throw InputError(where, "period_s: expected a control period > 0 s, got " + std::to_string(period_s));
  if (!(std::isfinite(duration_s) && duration_s >= 0.0))
    throw InputError(where, "duration_s: expected >= 0 s (0: until stopped), got " + std::to_string(duration_s));
  if (max_consecutive_overruns < 0)
    throw InputError(where, "realtime.max_consecutive_overruns: expected >= 0 (0: only counted), got " +
                                std::to_string(max_consecutive_overruns));
  if (watchdog_periods < 0)
    throw InputError(
        where, "realtime.watchdog_periods: expected >= 0 (0: no watchdog), got " + std::to_string(watchdog_periods));
}

Session::~Session() { stop_watchdog(); }

TrustedInputs Session::trusted() const {
  if (robot_failed_) return TrustedInputs::kNone;  // no pose, no way to send a target
  if (ft_failed_) return TrustedInputs::kPose;     // a retract in contact runs blind
  return TrustedInputs::kPoseAndForce;             // the haptic device only
}

void Session::latch_watchdog_stop(double t_s) {
  if (!watchdog_fired_.load(std::memory_order_acquire) || watchdog_seen_) return;
  watchdog_seen_ = true;
  result_.watchdog_fired = true;
  char text[160];
  std::snprintf(
      text, sizeof text,
      "watchdog: no control tick started for %.1f ms (limit %d periods of %.1f ms); the watchdog held the robot",
      watchdog_silence_s_.load() * 1e3, options_.watchdog_periods, options_.period_s * 1e3);
  const bool first = result_.stop == SafetyReason::kOk;
  session_stop(SafetyReason::kWatchdog, text, t_s);
  if (first) result_.stop_value = watchdog_silence_s_.load();
}

void Session::fault(const std::string& device, const ErrorSource& source, double t_s) {
  // A device that fails after the watchdog held the robot (a held Elite refuses targets,
  // its frames no longer show running) fails because of the hold: the watchdog is the reason.
  latch_watchdog_stop(t_s);
  if (result_.stop == SafetyReason::kOk) {
    result_.stop = SafetyReason::kDriverFault;
    result_.reason = device + ": " + source.last_error() + " (t = " + std::to_string(t_s) + " s)";
    result_.stop_t = t_s;
    result_.stop_figure = safety_reason_name(SafetyReason::kDriverFault);
  }
  controller_.trigger_stop(SafetyReason::kDriverFault, trusted());
}

void Session::session_stop(SafetyReason reason, const std::string& detail, double t_s) {
  if (result_.stop == SafetyReason::kOk) {
    result_.stop = reason;
    result_.reason = detail + " (t = " + std::to_string(t_s) + " s)";
    result_.stop_t = t_s;
    result_.stop_figure = safety_reason_name(reason);
  }
  controller_.trigger_stop(reason, trusted());
}

void Session::record_stop(const ControllerOutput& out, double t_s) {
  latch_watchdog_stop(t_s);
  if (result_.stop != SafetyReason::kOk || out.safety == SafetyReason::kOk) return;
  result_.stop = out.safety;
  result_.reason =
      std::string("protective stop: ") + safety_reason_name(out.safety) + " (t = " + std::to_string(t_s) + " s)";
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

bool Session::step_tick(double t_s, double dt_s) {
  // The watchdog held the robot while this thread was away: latch its stop before stepping.
  latch_watchdog_stop(t_s);
  ControllerInput in = have_input_ ? last_input_ : ControllerInput{};
  if (!have_input_) in.tcp_RB.p.setConstant(std::numeric_limits<double>::quiet_NaN());  // no pose measured yet
  in.t = t_s;
  // Every device is read until it fails; a failed one keeps its last reading (and stamp).
  if (!robot_failed_) {
    if (robot_.read_state(state_)) {
      have_state_ = true;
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
  const ControllerOutput out = controller_.step(in, dt_s);
  unplayed_ = false;
  record_stop(out, t_s);
  if (watchdog_fired_.load(std::memory_order_acquire)) {
    // Held from the watchdog thread during this tick: nothing more is sent (the next tick
    // latches the stop); hold() again is harmless.
    robot_.hold();
  } else if (out.stop_action == StopAction::kRetract) {
    // Relieve, then hold. A robot with a point-to-point motion (an Elite EC's moveByLine)
    // gets one move to the retract's farthest pose on the stop tick, whatever its streaming
    // did (a clear may have ended it); hold() then ends that move where the controller's
    // retract ends (released, or the full distance). Otherwise the retract's targets are
    // streamed: on the stop tick the robot first discards what it has queued (the press that
    // caused the stop, behind its command latency), so the retract is the next thing it plays.
    if (!retracting_) {
      relieving_ = robot_.can_relieve();
      if (relieving_ && !robot_.relieve(out.retract_end_RB, out.retract_speed_m_s)) {
        robot_failed_ = true;
        fault("robot", robot_, t_s);
        robot_.hold();
      } else if (!relieving_) {
        robot_.brake();
      }
    }
    if (!relieving_ && !robot_failed_ && !robot_.send_target(out.cmd_RB)) {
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
    } else if (!robot_.taking_targets() && have_state_) {
      controller_.continue_from(state_.tcp_RB);  // not played: the arm rests where it is
      unplayed_ = true;
    }
  }
  retracting_ = out.stop_action == StopAction::kRetract && !robot_failed_ && !watchdog_fired_.load();
  if (out.safety != SafetyReason::kOk) {
    result_.stop_action = out.stop_action;
    result_.retract_m = out.retract_m;
  }
  if (std::isfinite(out.force_bound_n) && !(out.force_bound_n <= result_.peak_force_bound_n))  // NaN-safe max
    result_.peak_force_bound_n = out.force_bound_n;
  last_input_ = in;
  last_output_ = out;
  have_input_ = true;
  ++result_.ticks;
  return retracting_ || !(options_.end_on_stop && result_.stop != SafetyReason::kOk);
}

void Session::emit(const TickTiming& timing) {
  if (sink_) {
    TickTiming t = timing;
    t.unplayed = unplayed_;
    sink_->set_timing(t);
    sink_->write(last_input_, last_output_);
    if (!log_failed_) {
      if (const char* why = sink_->failure()) {
        log_failed_ = true;
        session_stop(SafetyReason::kLogFailure, std::string("tick log: ") + why, last_input_.t);
      }
    }
  }
  if (observer_) observer_(last_input_, last_output_);
}

bool Session::tick(double t_s) {
  const bool go = step_tick(t_s, options_.period_s);
  emit(TickTiming{});
  return go;
}

void Session::watchdog_loop() {
  if (options_.watchdog_thread_init) options_.watchdog_thread_init();
  const double limit_s = options_.watchdog_periods * options_.period_s;
  const auto poll = std::chrono::duration<double>(0.25 * options_.period_s);
  std::unique_lock<std::mutex> lock(watchdog_mutex_);
  while (!watchdog_quit_) {
    watchdog_cv_.wait_for(lock, poll);
    if (watchdog_quit_) break;
    const double silence = clock_.now() - heartbeat_s_.load(std::memory_order_acquire);
    if (silence > limit_s) {
      watchdog_silence_s_.store(silence);
      watchdog_fired_.store(true, std::memory_order_release);
      lock.unlock();
      robot_.hold();  // RobotInterface::hold is safe from another thread
      return;
    }
  }
}

void Session::start_watchdog() {
  if (!clock_.wall_time() || options_.watchdog_periods <= 0 || watchdog_.joinable()) return;
  heartbeat_s_.store(clock_.now());
  watchdog_quit_ = false;
  watchdog_ = std::thread([this] { watchdog_loop(); });
}

void Session::stop_watchdog() {
  if (!watchdog_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(watchdog_mutex_);
    watchdog_quit_ = true;
  }
  watchdog_cv_.notify_all();
  watchdog_.join();
}

SessionResult Session::run(const std::atomic<bool>* stop_flag) {
  const long n_ticks = options_.duration_s > 0.0 ? std::lround(options_.duration_s / options_.period_s) : -1;
  const bool wall = clock_.wall_time();
  const double period = options_.period_s;
  const double t0 = clock_.now();
  start_watchdog();
  int consecutive_overruns = 0;
  long skipped = 0;  // deadlines skipped just before tick k
  // k: the period boundary of this tick (due at t0 + k·period); prev_k: the last tick's.
  for (long k = 0, prev_k = -1; n_ticks < 0 || k < n_ticks || retracting_;) {
    // Ctrl-C holds at the next tick, except in a retract: that is finished first (at most
    // retract_max_m at the retract speed, then retract_settle_s), so the probe does not
    // stay pressed with the force that stopped it.
    if (stop_flag && stop_flag->load() && !retracting_) {
      result_.interrupted = true;
      robot_.hold();
      break;
    }
    const double deadline = t0 + static_cast<double>(k) * period;
    const double start = wall ? clock_.now() : deadline;
    if (wall) heartbeat_s_.store(start, std::memory_order_release);
    // dt: the whole periods since the last tick (one, unless deadlines were skipped).
    const double dt = prev_k < 0 ? period : static_cast<double>(k - prev_k) * period;
    const bool go = step_tick(start, dt);
    TickTiming timing;
    long next = k + 1;
    if (wall) {
      const double end = clock_.now();
      timing.lateness_s = start - deadline;
      timing.duration_s = end - start;
      timing.skipped = skipped;
      if (timing.lateness_s > result_.max_lateness_s) result_.max_lateness_s = timing.lateness_s;
      if (timing.duration_s > result_.max_duration_s) result_.max_duration_s = timing.duration_s;
      if (end > t0 + static_cast<double>(next) * period) {
        // Overrun: the next deadline is the next period boundary still in the future.
        ++result_.overrun_ticks;
        ++consecutive_overruns;
        next = static_cast<long>(std::floor((end - t0) / period)) + 1;
        while (t0 + static_cast<double>(next) * period <= end) ++next;
        if (options_.max_consecutive_overruns > 0 && consecutive_overruns >= options_.max_consecutive_overruns) {
          char text[200];
          std::snprintf(text, sizeof text,
                        "tick overrun: %d consecutive ticks ended past their next deadline (the last took %.1f ms, "
                        "started %.1f ms late; period %.1f ms)",
                        consecutive_overruns, timing.duration_s * 1e3, timing.lateness_s * 1e3, period * 1e3);
          session_stop(SafetyReason::kTickOverrun, text, start);
          result_.stop_value = timing.lateness_s + timing.duration_s;
        }
      } else {
        consecutive_overruns = 0;
      }
    }
    emit(timing);
    skipped = next - k - 1;
    result_.skipped_ticks += skipped;
    prev_k = k;
    k = next;
    if (!go) break;  // a stop decided after the tick (overrun, log failure) gets its hold tick next
    clock_.sleep_until(t0 + static_cast<double>(k) * period);
  }
  stop_watchdog();
  return result_;
}

}  // namespace hrcscan
