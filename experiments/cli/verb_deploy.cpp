// hrcscan deploy: the controller on the real hardware — an Elite EC arm, an
// ATI Net F/T and a haptic master feeding the haptic UDP packet — over the
// same Session that runs in simulation. Records the tick log, shows a live
// status line, stops safely on Ctrl-C, and exits non-zero with the reason on
// a fault or a protective stop.

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <unistd.h>

#include "core/config/robot_timing_file.hpp"
#include "core/control/hybrid_controller.hpp"
#include "core/drivers/haptic_udp.hpp"
#include "core/io/input_error.hpp"
#include "core/io/tick_log.hpp"
#include "core/robot/session.hpp"
#include "experiments/cli/interrupt_guard.hpp"
#include "experiments/cli/verb.hpp"
#include "experiments/deploy_config.hpp"
#include "experiments/deploy_devices.hpp"
#include "experiments/ft_free_space_check.hpp"
#include "experiments/deploy_preflight.hpp"
#include "experiments/deploy_summary.hpp"

namespace hrcscan::cli {


class DeployVerb final : public Verb {
 public:
  void setup(CLI::App& app) override {
    app.add_option("--config", config_, "deploy YAML (see data/deploy/loopback.yaml)")
        ->required()
        ->check(CLI::ExistingFile);
    app.add_option("--params", params_, "parameters YAML merged after the file's own; repeat to merge more")
        ->check(CLI::ExistingFile);
    app.add_option("--log", log_, "tick log path (overrides the file's `log`)");
    app.add_option("--duration", duration_s_, "run for this long (s; overrides the file's duration_s; 0: until Ctrl-C)")
        ->check(CLI::NonNegativeNumber);
    app.add_flag("--quiet", quiet_, "no live status line");
    app.add_flag("--clear-alarm", clear_alarm_,
                 "clear a latched alarm or collision of the robot at start (the operator's decision, logged); "
                 "without it deploy refuses to start and names the alarm");
    app.add_flag("--no-load-compensation", choices_.no_load_compensation,
                 "run without a load from a parameters file: gravity and F/T bias not compensated (logged)");
    app.add_flag("--no-friction-compensation", choices_.no_friction_compensation,
                 "run without a friction coefficient from a parameters file: friction compensation off (logged)");
    app.add_flag("--allow-unvalidated-gains", choices_.allow_unvalidated_gains,
                 "run gains whose validated latency range is absent or does not cover the deploy's command "
                 "latency (logged)");
  }

  int run() override {
    DeployConfig cfg = load_deploy_config(config_, params_);
    if (!log_.empty()) cfg.log_path = log_;
    if (duration_s_ >= 0.0) cfg.duration_s = duration_s_;
    cfg.robot.clear_alarm = clear_alarm_;
    // No silent defaults on the robot: the load, μ and validated gains, or the user's explicit choice.
    const std::vector<std::string> notes = apply_deploy_preflight(cfg, load_deploy_timing(config_), choices_, config_);
    std::string overrides;
    for (const auto& note : notes) {
      std::cerr << "hrcscan deploy: " << note << "\n";
      overrides += (overrides.empty() ? "" : "; ") + note;
    }

    DeployDevices devices(cfg);  // reads the URDF: InputError on a bad file
    HybridController controller(cfg.controller, cfg.params);

    std::unique_ptr<drivers::HapticUdpDevice> haptic;
    const char* step = "haptic device: ";
    try {
      haptic = std::make_unique<drivers::HapticUdpDevice>(cfg.haptic);
      status("waiting for haptic packets on " + cfg.haptic.bind_address + ":" + std::to_string(haptic->port()) +
             (cfg.haptic.key ? " (version 2, signed with haptic.key_file; release the clutch to start)"
                             : " (version 1, unsigned: loopback only)"));
      haptic->wait_for_first();
      step = "";  // the devices name themselves
      devices.connect([this](const std::string& text) { status(text); });
      if (!devices.robot().cleared_alarm().empty()) {  // always logged, --quiet or not
        std::cerr << "hrcscan deploy: --clear-alarm: the operator cleared " << devices.robot().cleared_alarm() << "\n";
      }
      check_free_space_force(devices, cfg);
    } catch (const drivers::DriverError& e) {
      std::cerr << "hrcscan deploy: " << step << e.what() << "\n";
      return 1;
    }
    drivers::EliteRobot& robot = devices.robot();
    drivers::NetFtSensor& ft = devices.ft();
    drivers::WallClock& clock = devices.clock();

    if (cfg.log_path.has_parent_path()) std::filesystem::create_directories(cfg.log_path.parent_path());
    std::ofstream log(cfg.log_path);
    if (!log) {
      std::cerr << "hrcscan deploy: cannot write the tick log " << cfg.log_path << "\n";
      return 1;
    }
    TickLogWriter writer(log);

    SessionOptions options;
    options.period_s = cfg.period_s;
    options.duration_s = cfg.duration_s;
    options.end_on_stop = true;
    Session session(robot, ft, *haptic, clock, controller, options);
    session.set_sink(&writer);
    const bool tty = isatty(STDERR_FILENO) != 0;
    const char* mode = cfg.controller.mode == ControlMode::kHybrid ? "hybrid" : "teleop";
    long tick = 0;
    session.set_observer([&](const ControllerInput& in, const ControllerOutput& out) {
      ++tick;
      if (tick % 50 == 0) log.flush();  // the log is readable up to about a second before any crash
      if (quiet_ || tick % (tty ? 5 : 50) != 0) return;
      std::fprintf(stderr, "%st %8.2f s  Fz %7.2f N (fd %5.1f)  mode %s %s%s  safety %s%s", tty ? "\r" : "", in.t,
                   out.external_SS.force.z(), out.desired_force_n, mode, out.in_contact ? "contact" : "free",
                   in.haptic.button ? " clutch" : "", safety_reason_name(out.safety), tty ? "   " : "\n");
    });

    status("running (Ctrl-C stops safely); tick log " + cfg.log_path.string());
    SessionResult result;
    {
      InterruptGuard guard;
      result = session.run(&guard.flag());
    }
    devices.close();
    log.flush();
    if (!robot.hold_report().empty()) status("robot hold: " + robot.hold_report());
    const std::filesystem::path summary_path = deploy_summary_path(cfg.log_path);
    try {
      write_deploy_summary(summary_path, result, cfg.period_s, cfg.log_path);
    } catch (const std::exception& e) {
      std::cerr << "hrcscan deploy: cannot write the summary " << summary_path << ": " << e.what() << "\n";
    }
    if (tty && !quiet_) std::fputc('\n', stderr);

    const drivers::NetFtStats fs = ft.stats();
    const drivers::HapticUdpStats hs = haptic->stats();
    std::fprintf(stderr,
                 "hrcscan deploy: %ld ticks (%.2f s); F/T %ld records, %ld dropped, %ld out of order; "
                 "haptic %ld packets, %ld lost, %ld rejected (%ld bad MAC, %ld replayed, %ld out of order, "
                 "%ld truncated, %ld unsigned, %ld new session refused), %ld malformed, %ld restarts%s%s\n",
                 result.ticks, static_cast<double>(result.ticks) * cfg.period_s, fs.records, fs.dropped,
                 fs.out_of_order, hs.packets, hs.lost, hs.rejected(), hs.bad_mac, hs.replayed, hs.out_of_order,
                 hs.truncated, hs.unauthenticated, hs.session_refused, hs.malformed, hs.restarts,
                 overrides.empty() ? "" : "; ran with ", overrides.c_str());
    if (result.stop != SafetyReason::kOk) {
      std::cerr << "hrcscan deploy: stopped: " << result.reason << "\n";
      return 1;
    }
    std::cerr << "hrcscan deploy: " << (result.interrupted ? "interrupted (Ctrl-C): stopped safely" : "done") << "\n";
    return 0;
  }

 private:
  void status(const std::string& text) const {
    if (!quiet_) std::cerr << "hrcscan deploy: " << text << "\n";
  }

  std::string config_;
  std::vector<std::string> params_;
  std::string log_;
  double duration_s_ = -1.0;
  bool quiet_ = false;
  bool clear_alarm_ = false;
  DeployChoices choices_;
};

HRCSCAN_REGISTER_VERB(DeployVerb, "deploy", "Run the controller on the Elite robot, Net F/T and haptic master")

}  // namespace hrcscan::cli
