#pragma once
// Ctrl-C on the real robot: a handler that only raises a flag (InterruptGuard),
// and a robot that refuses new targets once it is raised, holding instead
// (InterruptibleRobot) — so a collection loop written against RobotInterface
// ends at its next tick with the arm still, and the verb reports it.

#include <atomic>
#include <csignal>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include "core/robot/interfaces.hpp"

namespace hrcscan::cli {

/// SIGINT (Ctrl-C), SIGTERM and SIGHUP (a closed terminal or SSH session) raise flag()
/// for the lifetime of the guard (then the old handlers and signal mask return).
///
/// The guard blocks the three signals in the thread that makes it, so every thread that
/// thread starts afterwards (the control loop's helpers, the drivers' receivers, the log
/// writer) inherits the block and is never interrupted by them (no EINTR in a driver);
/// a thread of the guard's own takes them (sigtimedwait). The first raises the flag. A
/// second one, while the first is being handled, runs the on_second_interrupt() action
/// (e.g. the robot's hold: `stop`), says so on stderr and exits at once with 128 + the
/// signal's number. Make the guard before starting any thread: a thread started earlier
/// keeps the signals unblocked, and its handler only raises the flag.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

  const std::atomic<bool>& flag() const;
  bool interrupted() const { return flag().load(); }
  /// The first signal caught: "SIGINT", "SIGTERM", "SIGHUP" ("" if none).
  const char* signal_name() const;
  /// What a second signal does before the process exits (runs on the guard's thread; it
  /// must not wait for the thread that is stopping). Replaces the previous action.
  void on_second_interrupt(std::function<void()> action);

 private:
  void wait_loop();

  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
  struct sigaction old_hup_ {};
  sigset_t old_mask_{};
  std::atomic<bool> stop_{false};
  std::mutex action_mutex_;
  std::function<void()> second_action_;
  std::thread thread_;
};

/// `robot`, except that once `stop` is raised send_target() holds the robot and
/// fails with "interrupted (Ctrl-C)".
class InterruptibleRobot final : public RobotInterface {
 public:
  InterruptibleRobot(RobotInterface& robot, const std::atomic<bool>& stop) : robot_(robot), stop_(stop) {}
  bool read_state(RobotState& state) override { return robot_.read_state(state); }
  bool send_target(const Pose& tcp_RB) override;
  void hold() override { robot_.hold(); }
  bool brake() override { return robot_.brake(); }
  bool can_relieve() const override { return robot_.can_relieve(); }
  bool taking_targets() const override { return robot_.taking_targets(); }
  bool relieve(const Pose& tcp_RB, double speed_m_s) override { return robot_.relieve(tcp_RB, speed_m_s); }
  const std::string& last_error() const override { return interrupted_ ? error_ : robot_.last_error(); }

 private:
  RobotInterface& robot_;
  const std::atomic<bool>& stop_;
  bool interrupted_ = false;
  std::string error_ = "interrupted (Ctrl-C)";
};

/// Runs `collect(robot)` with Ctrl-C holding the robot: an interrupted run
/// throws std::runtime_error("interrupted (Ctrl-C): the robot holds; nothing written").
template <class Collect>
auto collect_interruptibly(RobotInterface& robot, Collect&& collect) {
  InterruptGuard guard;
  InterruptibleRobot interruptible(robot, guard.flag());
  try {
    return collect(static_cast<RobotInterface&>(interruptible));
  } catch (const std::exception&) {
    if (guard.interrupted()) throw std::runtime_error("interrupted (Ctrl-C): the robot holds; nothing written");
    throw;
  }
}

}  // namespace hrcscan::cli
