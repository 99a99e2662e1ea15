#pragma once
// A deploy, in the one order of operations `hrcscan deploy` and the in-process
// tests follow (this file is where a deploy starts):
//
//   DeployRun run(request, reporter);  1. the deploy file and --params, the command line's
//                                         overrides, the preflight (no silent default for the
//                                         load, μ or the gains' validated latency), the OS's
//                                         real-time grant, the URDF and the controller, before
//                                         any device is touched;
//   run.open();                        2. the haptic master's first packet, the F/T stream, the
//                                         Elite start-up sequence, the free-space F/T check;
//   run.run(&stop_flag);               3. the tick log and its status line, the Session on the
//                                         real-time loop until the duration, a stop or the flag;
//                                         then the devices closed (the arm held), the log
//                                         finished and the summary written.
//
// Errors keep the CLI's exit codes: stage 1 throws InputError (bad input, 2) or
// RealtimeError (refused by the OS, 2), stage 2 throws drivers::DriverError naming the
// device (1); run() returns the exit code (0 done or interrupted, 1 stopped, log failed;
// 2 refused by the OS at the control thread's entry) and never throws for what happens
// on the robot. The caller's live view attaches to the log's ring through the reporter.

#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/control/hybrid_controller.hpp"
#include "core/deploy/deploy_config.hpp"
#include "core/deploy/deploy_devices.hpp"
#include "core/deploy/deploy_preflight.hpp"
#include "core/drivers/haptic_udp.hpp"
#include "core/log/tick_ring.hpp"
#include "core/robot/session.hpp"

namespace hrcscan::deploy {

/// What the operator asked on the command line; each set field overrides the deploy file's.
struct DeployRequest {
  std::filesystem::path config;     ///< deploy.yaml
  std::vector<std::string> params;  ///< parameters files merged after the file's own
  std::filesystem::path log;        ///< empty: the file's `log`
  double duration_s = -1.0;         ///< < 0: the file's duration_s; 0: until the stop flag
  bool realtime = false;            ///< --realtime: realtime.enabled
  bool clear_alarm = false;         ///< --clear-alarm
  bool quiet = false;               ///< no status line, no progress lines
  DeployChoices choices;            ///< the operator's explicit go-withouts
};

class DeployRun;

/// Where a deploy's words go and how a view joins it. Every member may be empty.
struct DeployReporter {
  /// A line that is always printed (the gains, the overrides, the cleared alarm, the summary).
  std::function<void(const std::string&)> say;
  /// A progress line (not called when quiet).
  std::function<void(const std::string&)> status;
  /// The tick log's ring exists (a view may read it, lock-free, until `detach`).
  std::function<void(const TickRing&, DeployRun&)> attach;
  /// The ring and the drivers are about to go: a view stops reading here.
  std::function<void()> detach;
};

class DeployRun {
 public:
  /// Stage 1. Throws InputError (naming the file and key) or RealtimeError.
  DeployRun(const DeployRequest& request, DeployReporter reporter = {});
  ~DeployRun();
  DeployRun(const DeployRun&) = delete;
  DeployRun& operator=(const DeployRun&) = delete;

  /// Stage 2. Throws drivers::DriverError whose message names the device.
  void open();
  /// Stage 3 (after open()): returns the exit code. `stop` (may be null) ends the run, holding.
  int run(const std::atomic<bool>* stop);
  /// The signal that set `stop`, for the summary ("SIGTERM"; empty: none or Ctrl-C).
  void set_interrupted_by(std::function<std::string()> name) { interrupted_by_ = std::move(name); }

  const DeployConfig& config() const { return cfg_; }
  /// The preflight's notes (what ran without what, by the operator's choice).
  const std::vector<std::string>& overrides() const { return overrides_; }
  /// "gains: ..." — which set runs, with a latency schedule the one for this latency.
  const std::string& gains_line() const { return gains_line_; }

  /// The devices (connected after open()), for the caller's hooks (a second Ctrl-C holds the
  /// robot) and for tests that drive their own Session.
  DeployDevices& devices() { return *devices_; }
  HybridController& controller() { return *controller_; }
  /// After open().
  drivers::HapticUdpDevice& haptic() { return *haptic_; }
  bool opened() const { return opened_; }

 private:
  void say(const std::string& text) const;
  void status(const std::string& text) const;

  DeployRequest request_;
  DeployReporter reporter_;
  DeployConfig cfg_;
  std::vector<std::string> overrides_;
  std::string gains_line_;
  std::string approach_line_;  ///< approach_in_use
  std::function<std::string()> interrupted_by_;
  std::unique_ptr<DeployDevices> devices_;
  std::unique_ptr<drivers::HapticUdpDevice> haptic_;
  std::unique_ptr<HybridController> controller_;
  bool opened_ = false;
};

}  // namespace hrcscan::deploy
