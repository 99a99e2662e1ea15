#pragma once
// The control loop over the four interfaces: read robot, F/T and haptic, step
// the controller, send the target, record the tick. The same Session runs in
// the simulator, on the real robot, and in tests.
//
// On a wall clock (Clock::wall_time(), deploy) the loop is real-time: tick k is
// due at t0 + k·period and the Session sleeps to that absolute deadline; each
// tick's start lateness and duration are measured (TickTiming, logged); the
// tick's time `t` is its measured start, so the safety supervisor compares the
// inputs' stamps with the actual time. A tick that ends past the next deadline
// is an overrun: the deadlines it missed are skipped, never run back to back
// (the next tick is the next future period boundary, and the controller is
// stepped with dt = the whole periods since the last tick); max_consecutive_overruns
// overruns in a row stop (kTickOverrun). A watchdog thread holds the robot when no
// tick has started for watchdog_periods periods (kWatchdog). A sink that can no
// longer record (TickSink::failure) stops (kLogFailure). On a simulated clock none
// of this is measured: every tick starts at its deadline and its timing is 0.

#include <atomic>
#include <condition_variable>
#include <functional>
#include <limits>
#include <mutex>
#include <string>
#include <thread>

#include "core/control/hybrid_controller.hpp"
#include "core/robot/interfaces.hpp"

namespace hrcscan {

/// A tick's real-time figures (all 0 on a simulated clock).
struct TickTiming {
  double lateness_s = 0.0;  ///< the tick's measured start minus its deadline (s, >= 0 but for clock granularity)
  double duration_s = 0.0;  ///< from the tick's start to its target sent or hold done (s)
  long skipped = 0;         ///< deadlines skipped just before this tick (the previous tick overran them)
  /// The robot took no target this tick (an EC re-initialising TT after a brake): the controller
  /// continued from the measured pose (HybridController::continue_from), which replay repeats.
  bool unplayed = false;
};

/// Receives every tick (the tick log writer implements this). Called on the control
/// thread: write() must not block, allocate or do I/O in deploy (core/log/tick_log_thread.hpp).
class TickSink {
 public:
  virtual ~TickSink() = default;
  /// The timing of the tick whose write() follows (default: ignored).
  virtual void set_timing(const TickTiming& /*timing*/) {}
  virtual void write(const ControllerInput& in, const ControllerOutput& out) = 0;
  /// Non-null once the sink can no longer record every tick (a full ring, a write
  /// error): what went wrong. The Session then stops with kLogFailure naming it.
  virtual const char* failure() const { return nullptr; }
};

struct SessionOptions {
  double period_s = 0.02;   ///< control period
  double duration_s = 0.0;  ///< 0: until stopped
  /// End the run at the first protective stop (deploy does; a batch run may not).
  bool end_on_stop = true;
  /// Wall clock only: this many ticks in a row ending past their next deadline stop the
  /// session (kTickOverrun). 0: overruns are only counted.
  int max_consecutive_overruns = 5;
  /// Wall clock only: a watchdog thread holds the robot (RobotInterface::hold, from its
  /// thread) when no tick has started for this many periods, and the session stops
  /// (kWatchdog). 0: no watchdog.
  int watchdog_periods = 3;
  /// Called first on the watchdog thread (e.g. to give it a real-time priority); may be empty.
  std::function<void()> watchdog_thread_init;

  /// Throws InputError("<where>: <key>: ...") for options the loop cannot run: period_s
  /// finite and > 0, duration_s finite and >= 0, max_consecutive_overruns and
  /// watchdog_periods >= 0 (keys as deploy.yaml spells them). Session's constructor calls it.
  void validate(const std::string& where = "session options") const;
};

struct SessionResult {
  long ticks = 0;
  SafetyReason stop = SafetyReason::kOk;
  std::string reason;        ///< human-readable: the safety reason and, for a driver fault, the driver's error
  bool interrupted = false;  ///< ended by the stop flag (Ctrl-C), not by duration or fault
  double stop_t = std::numeric_limits<double>::quiet_NaN();  ///< time of the stop tick (s)
  /// The figure that fired the stop (ControllerOutput::safety_value, in safety_value_unit(stop)).
  double stop_value = std::numeric_limits<double>::quiet_NaN();
  /// The reflex and its figure, e.g. "force_limit_raw 41.2 N" (just the name without a figure).
  std::string stop_figure;
  StopAction stop_action = StopAction::kNone;                       ///< the last tick's: kHold once a retract is done
  double retract_m = 0.0;                                           ///< commanded retract from the stop pose (m)
  double retract_end_t = std::numeric_limits<double>::quiet_NaN();  ///< the first holding tick after a retract (s)
  /// The largest per-tick compensated raw force bound of the run (N; NaN if none was had).
  double peak_force_bound_n = std::numeric_limits<double>::quiet_NaN();
  // Real-time figures (wall clock only; 0 on a simulated clock).
  long skipped_ticks = 0;       ///< deadlines skipped after overruns (never run late back to back)
  long overrun_ticks = 0;       ///< ticks that ended past their next deadline
  double max_lateness_s = 0.0;  ///< the latest tick start (s after its deadline)
  double max_duration_s = 0.0;  ///< the longest tick (s)
  bool watchdog_fired = false;  ///< the watchdog held the robot
};

class Session {
 public:
  /// Borrows every argument; none is owned. They must outlive the Session.
  Session(RobotInterface& robot, ForceTorqueSensor& ft, HapticDevice& haptic, Clock& clock,
          HybridController& controller, SessionOptions options);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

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
  /// The tick without its record: returns false once the session must end.
  bool step_tick(double t_s, double dt_s);
  /// Hands the tick's record to the sink and the observer; a failed sink stops.
  void emit(const TickTiming& timing);
  void fault(const std::string& device, const ErrorSource& source, double t_s);
  /// A stop the Session decides (overrun, watchdog, log failure): latched in the controller.
  void session_stop(SafetyReason reason, const std::string& detail, double t_s);
  /// Records the watchdog's stop once it has fired (first reason wins).
  void latch_watchdog_stop(double t_s);
  void record_stop(const ControllerOutput& out, double t_s);
  void watchdog_loop();
  void start_watchdog();
  void stop_watchdog();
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
  bool relieving_ = false;   ///< this retract is the robot's own move (RobotInterface::relieve), not streamed
  bool have_state_ = false;  ///< state_ holds a measured state
  bool unplayed_ = false;    ///< this tick's target was not taken (TickTiming::unplayed)
  ControllerOutput last_output_;
  SessionResult result_;

  // Watchdog (wall clock): the control thread stores each tick's start; the watchdog
  // thread reads it. Nothing here blocks the control thread.
  std::atomic<double> heartbeat_s_{0.0};
  std::atomic<bool> watchdog_fired_{false};
  std::atomic<double> watchdog_silence_s_{0.0};  ///< how long no tick had started when it fired
  bool watchdog_seen_ = false;                   ///< the control thread has recorded the stop
  bool log_failed_ = false;
  std::thread watchdog_;
  std::mutex watchdog_mutex_;  ///< the watchdog thread's sleep only (never taken in a tick)
  std::condition_variable watchdog_cv_;
  bool watchdog_quit_ = false;
};

}  // namespace hrcscan
