#pragma once
// deploy.yaml: everything `hrcscan deploy` needs to run the controller on the
// real robot — the three drivers' addresses, ports and settings, the control
// period, the controller configuration and parameters, the tick log path.
// Validated key by key (unknown keys rejected); paths are relative to the file.
// data/deploy/loopback.yaml documents every key with its default.

#include <filesystem>
#include <string>
#include <vector>

#include "core/control/controller_config.hpp"
#include "core/control/parameters.hpp"
#include "core/drivers/elite_robot.hpp"
#include "core/drivers/haptic_udp.hpp"
#include "core/drivers/netft_sensor.hpp"
#include "core/robot/session.hpp"

namespace hrcscan::deploy {

/// deploy.yaml's `realtime:` section: the loop's real-time behaviour (core/robot/session.hpp)
/// and what `--realtime` asks of the OS (core/deploy/realtime_setup.hpp).
struct DeployRealtime {
  bool enabled = false;     ///< also `--realtime`: SCHED_FIFO, mlockall, CPU affinity
  int priority = 80;        ///< SCHED_FIFO priority of the control thread, 1–98 (the watchdog runs one above)
  int cpu = -1;             ///< the CPU the control thread is pinned to; -1: not pinned
  bool lock_memory = true;  ///< mlockall(MCL_CURRENT | MCL_FUTURE)
  /// false: a request the OS refuses is one error line and exit 2; true: a warning and on without it.
  bool best_effort = false;
  int max_consecutive_overruns = 5;  ///< ticks in a row past their next deadline that stop (1–1000)
  int watchdog_periods = 3;          ///< no tick for this many periods: the watchdog holds (2–100)
  long log_ring_ticks = 4096;        ///< tick records between the control thread and the log writer (16–1048576)

  /// Throws InputError("<where>: realtime.<key>: ...") outside the ranges above.
  void validate(const std::string& where = "realtime options") const;
};

struct DeployConfig {
  double period_s = 0.02;                             ///< control period = the TT sample time
  double duration_s = 0.0;                            ///< 0: until Ctrl-C or a stop
  std::filesystem::path log_path = "deploy_log.csv";  ///< the tick log
  ControllerConfig controller;
  Parameters params;
  drivers::EliteRobotOptions robot;
  drivers::NetFtOptions ft;
  drivers::HapticUdpOptions haptic;
  /// Deploy's start-up F/T check (ft.free_space_limit_n): in free space, with the
  /// calibrated load, |compensated force| must be below this (N).
  double free_space_limit_n = 1.0;
  DeployRealtime realtime;
  /// Whether the speed channel's command delay was given (robot.speed_delay_s, the timing
  /// section's or a timing file), and whether in robot.speed_delay_s: deploy refuses the speed
  /// channel on the default and a robot.speed_delay_s the timing contradicts, and gives the
  /// driver the timing's delay (apply_deploy_preflight); identify-latency, which measures it,
  /// runs without.
  bool speed_delay_given = false;
  bool speed_delay_in_robot = false;
};

/// Reads deploy.yaml; `extra_params` (e.g. --params) are merged after the
/// file's own `params`. Throws InputError naming the file and key.
/// Every part's validate() (the session's, the Elite's, the Net F/T's, the haptic's, the real
/// time's) with `where` (the file): what load_deploy_config and parse_deploy_config end with,
/// and what a program that builds a DeployConfig itself calls.
void validate(const DeployConfig& config, const std::string& where);

/// The Session's options of a deploy (period, duration, the real-time stops; end on a stop).
SessionOptions session_options(const DeployConfig& config);

DeployConfig load_deploy_config(const std::filesystem::path& path, const std::vector<std::string>& extra_params = {});
/// The same from text; relative paths are taken from `base_dir`.
DeployConfig parse_deploy_config(const std::string& text, const std::string& name,
                                 const std::filesystem::path& base_dir,
                                 const std::vector<std::string>& extra_params = {});

}  // namespace hrcscan::deploy
