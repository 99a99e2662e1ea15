#pragma once
// The four interfaces a world must implement for the Session to run the
// controller over it: the simulator (sim::World), the real drivers
// (core/drivers) and test doubles all implement these.
//
// Every read is non-blocking-ish and returns false on a failure (a dropped
// connection, a timeout, an error reply); `last_error()` then says why. None of
// them throws inside the control loop.

#include <array>
#include <limits>
#include <string>

#include "core/control/types.hpp"

namespace hrcscan {

using JointVector = Eigen::Matrix<double, 6, 1>;

/// The robot's measured state at `stamp_s` (seconds on the session clock).
struct RobotState {
  double stamp_s = 0.0;
  Pose tcp_RB;                          ///< TCP pose in RB
  JointVector q = JointVector::Zero();  ///< joint positions, rad
};

/// A mean F/T reading over the last control tick, in SS.
struct FtSample {
  double stamp_s = 0.0;
  Wrench wrench_SS;
  /// Per-axis extremes of the raw force over the tick's records (SS, N), so that a
  /// short impact is seen unfiltered; NaN where the source cannot tell (one record
  /// per tick: equal to the mean). The safety supervisor bounds the largest
  /// compensated force of the tick from these.
  Vec3 force_min_SS = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  Vec3 force_max_SS = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
};

/// A haptic reading with its time stamp.
struct HapticReading {
  double stamp_s = 0.0;
  HapticSample sample;
};

/// Something that can report an error string; the driver keeps it preallocated.
class ErrorSource {
 public:
  virtual ~ErrorSource() = default;
  /// Why the last call returned false ("" if it did not).
  virtual const std::string& last_error() const = 0;
};

/// A position-controlled arm that accepts Cartesian TCP targets in RB.
/// Implementations that need joint targets run IK (core/robot/kinematics.hpp).
class RobotInterface : public virtual ErrorSource {
 public:
  /// Reads the latest state. Returns false if none could be had.
  virtual bool read_state(RobotState& state) = 0;
  /// Sends the servo target for the coming control period. Returns false on failure.
  virtual bool send_target(const Pose& tcp_RB) = 0;
  /// Stops motion and holds the current pose (a protective stop). Best effort.
  /// Must be safe to call from another thread (the Session's watchdog) while the
  /// control thread is inside any other call of this interface; a second call is harmless.
  virtual void hold() = 0;
  /// Discards the targets sent but not yet played (an Elite EC's TT buffer): the
  /// arm stops where it is and goes on accepting targets. The controller asks for
  /// it at first touch, so the approach queued behind the command latency does
  /// not press on. Returns false where the robot cannot (then nothing happens).
  virtual bool brake() { return false; }
  /// False while the robot takes no target (an Elite EC setting TT up again after a clear
  /// that ended it): the arm rests where it stopped, and the Session has the controller
  /// continue from the measured pose rather than integrate commands nobody plays.
  virtual bool taking_targets() const { return true; }
  /// True if relieve() is supported (a point-to-point motion command independent of streaming).
  virtual bool can_relieve() const { return false; }
  /// Relieves a contact after a stop by one point-to-point motion of the TCP, in a straight
  /// line to `tcp_RB` at `speed_m_s`, whatever the streaming did before (an Elite EC: stop,
  /// then moveByLine). Returns true once it is under way (later read_state() calls supervise
  /// it; hold() ends it where it is); false if refused (last_error() says why).
  virtual bool relieve(const Pose& /*tcp_RB*/, double /*speed_m_s*/) { return false; }
};

/// A six-axis force/torque sensor.
class ForceTorqueSensor : public virtual ErrorSource {
 public:
  /// Reads the mean wrench over the last control period. Returns false on failure.
  virtual bool read(FtSample& sample) = 0;
};

/// A haptic master device (Touch X, or anything feeding the haptic UDP packet).
class HapticDevice : public virtual ErrorSource {
 public:
  virtual bool read(HapticReading& reading) = 0;
};

/// The session's clock. A simulator's clock advances the physics in `sleep_until`.
class Clock {
 public:
  virtual ~Clock() = default;
  /// Seconds since the session started.
  virtual double now() = 0;
  /// Returns once `now() >= t_s`.
  virtual void sleep_until(double t_s) = 0;
  /// True for a clock that runs on while a tick computes (deploy's WallClock): the
  /// Session then measures each tick's lateness and duration, skips the deadlines a
  /// late tick missed, counts overruns and may run a watchdog. False (a simulator's
  /// clock stands still between sleep_until calls): every tick starts at its
  /// deadline, and lateness and duration are logged as 0, so a simulated run's log
  /// stays bit-identical for a seed. now() of a wall clock must be callable from any thread.
  virtual bool wall_time() const { return false; }
};

}  // namespace hrcscan
