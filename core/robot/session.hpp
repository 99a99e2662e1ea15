#pragma once
// The control loop over the four interfaces: read robot, F/T and haptic, step
// the controller, send the target, record the tick. The same Session runs in
// the simulator, on the real robot, and in tests.

#include <atomic>
#include <functional>
#include <limits>
#include <string>

#include "core/control/hybrid_controller.hpp"
#include "core/robot/interfaces.hpp"

namespace hrcscan {

/// Receives every tick (the tick log writer implements this).
class TickSink {
 public:
  virtual ~TickSink() = default;
  virtual void write(const ControllerInput& in, const ControllerOutput& out) = 0;
};

struct SessionOptions {
  double period_s = 0.02;      ///< control period
  double duration_s = 0.0;     ///< 0: until stopped
  /// End the run at the first protective stop (deploy does; a batch run may not).
  bool end_on_stop = true;
};

struct SessionResult {
  long ticks = 0;
  SafetyReason stop = SafetyReason::kOk;
  std::string reason;  ///< human-readable: the safety reason and, for a driver fault, the driver's error
  bool interrupted = false;  ///< ended by the stop flag (Ctrl-C), not by duration or fault
  double stop_t = std::numeric_limits<double>::quiet_NaN();      ///< time of the stop tick (s)
  /// The figure that fired the stop (ControllerOutput::safety_value, in safety_value_unit(stop)).
  double stop_value = std::numeric_limits<double>::quiet_NaN();
  /// The reflex and its figure, e.g. "force_limit_raw 41.2 N" (just the name without a figure).
  std::string stop_figure;
  StopAction stop_action = StopAction::kNone;  ///< the last tick's: kHold once a retract is done
  double retract_m = 0.0;                      ///< commanded retract from the stop pose (m)
  double retract_end_t = std::numeric_limits<double>::quiet_NaN();  ///< the first holding tick after a retract (s)
  /// The largest per-tick compensated raw force bound of the run (N; NaN if none was had).
  double peak_force_bound_n = std::numeric_limits<double>::quiet_NaN();
};

class Session {
 public:
  /// Borrows every argument; none is owned. They must outlive the Session.
  Session(RobotInterface& robot, ForceTorqueSensor& ft, HapticDevice& haptic, Clock& clock,
          HybridController& controller, SessionOptions options);

  void set_sink(TickSink* sink) { sink_ = sink; }
  /// Called after each tick (e.g. a status line); may be empty.
  void set_observer(std::function<void(const ControllerInput&, const ControllerOutput&)> fn) {
    observer_ = std::move(fn);
  }

  /// One control tick at time `t_s`: reads each device not yet failed, steps the
  /// controller, sends its target (a retract target too), or holds on a stop.
  /// Returns false once the session must end.
  bool tick(double t_s);
  /// Ticks until duration, a stop (if end_on_stop) or `*stop_flag` becomes true. A
  /// retract in progress (StopAction::kRetract) is always finished first: its targets
  /// are sent until the controller holds, then hold() is called.
  SessionResult run(const std::atomic<bool>* stop_flag = nullptr);

  const SessionResult& result() const { return result_; }

 private:
  void fault(const std::string& device, const ErrorSource& source, double t_s);
  void record_stop(const ControllerOutput& out, double t_s);
  /// What the controller may still trust after the device failures so far.
  TrustedInputs trusted() const;

  RobotInterface& robot_;
  ForceTorqueSensor& ft_;
  HapticDevice& haptic_;
  Clock& clock_;
  HybridController& controller_;
  SessionOptions options_;
  TickSink* sink_ = nullptr;
  std::function<void(const ControllerInput&, const ControllerOutput&)> observer_;

  RobotState state_;
  FtSample ft_sample_;
  HapticReading haptic_reading_;
  ControllerInput last_input_;
  bool have_input_ = false;
  bool robot_failed_ = false, ft_failed_ = false, haptic_failed_ = false;
  bool retracting_ = false;
  SessionResult result_;
};

}  // namespace hrcscan
