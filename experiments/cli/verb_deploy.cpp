// hrcscan deploy: the controller on the real hardware — an Elite EC arm, an
// ATI Net F/T and a haptic master feeding the haptic UDP packet — over the
// same Session that runs in simulation, on a real-time loop (absolute-time
// ticks, overruns skipped and bounded, a watchdog; `--realtime`: SCHED_FIFO,
// mlockall, CPU affinity). The tick log and the live status line are written by
// a thread of their own from a ring of preallocated records, never by the
// control thread; `--live` serves a browser view that reads the same ring
// (experiments/live/). Ctrl-C, SIGTERM and SIGHUP stop safely (exit 0), taken by a
// thread of their own (blocked in every other thread); a second one while stopping
// holds the robot (`stop`) and exits at once (128 + the signal); SIGPIPE is
// ignored; a fault, a protective stop, an overrun, the watchdog or a log that
// cannot be written stop with the reason (exit 1); bad input exits 2.

#include <fcntl.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <unistd.h>

#include "core/config/robot_timing_file.hpp"
#include "core/control/hybrid_controller.hpp"
#include "core/drivers/haptic_udp.hpp"
#include "core/io/input_error.hpp"
#include "core/io/tick_log_thread.hpp"
#include "core/io/tick_status_thread.hpp"
#include "core/robot/session.hpp"
#include "experiments/cli/interrupt_guard.hpp"
#include "experiments/cli/live_options.hpp"
#include "experiments/cli/verb.hpp"
#include "experiments/deploy_config.hpp"
#include "experiments/deploy_devices.hpp"
#include "experiments/ft_free_space_check.hpp"
#include "experiments/deploy_preflight.hpp"
#include "experiments/deploy_summary.hpp"
#include "experiments/realtime_setup.hpp"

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
    app.add_flag("--realtime", realtime_,
                 "run the control thread SCHED_FIFO at realtime.priority, pinned to realtime.cpu, memory locked "
                 "(deploy.yaml `realtime:`); refused by the OS: one error line and exit 2, unless "
                 "realtime.best_effort");
    app.add_flag("--clear-alarm", clear_alarm_,
                 "clear a latched alarm or collision of the robot at start (the operator's decision, logged); "
                 "without it deploy refuses to start and names the alarm");
    app.add_flag("--no-load-compensation", choices_.no_load_compensation,
                 "run without a load from a parameters file: gravity and F/T bias not compensated (logged)");
    app.add_flag("--no-friction-compensation", choices_.no_friction_compensation,
                 "run without a friction coefficient from a parameters file: friction compensation off (logged)");
    live_.add(app);
    app.add_flag("--allow-unvalidated-gains", choices_.allow_unvalidated_gains,
                 "run gains whose validated latency range is absent or does not cover the deploy's command "
                 "latency (logged)");
  }

  int run() override {
    // A closed pipe on stderr (`| tee` gone, an SSH session dropped) must not kill the run:
    // the write fails instead, and the stop, the log and the summary still happen.
    std::signal(SIGPIPE, SIG_IGN);
    // From here SIGINT / SIGTERM / SIGHUP raise the flag (a signal during start-up ends the
    // run at its first tick, holding), and are blocked in every thread started below.
    InterruptGuard guard;
    DeployConfig cfg = load_deploy_config(config_, params_);
    if (!log_.empty()) cfg.log_path = log_;
    if (duration_s_ >= 0.0) cfg.duration_s = duration_s_;
    if (realtime_) cfg.realtime.enabled = true;
    cfg.robot.clear_alarm = clear_alarm_;
    // No silent defaults on the robot: the load, μ and validated gains, or the user's explicit choice.
    const RobotTiming timing = load_deploy_timing(config_);
    const std::vector<std::string> notes = apply_deploy_preflight(cfg, timing, choices_, config_);
    std::string overrides;
    for (const auto& note : notes) {
      std::cerr << "hrcscan deploy: " << note << "\n";
      overrides += (overrides.empty() ? "" : "; ") + note;
    }

    // Before any device is touched: the OS's refusal is bad input (exit 2).
    try {
      for (const auto& w : check_realtime(cfg.realtime)) std::cerr << "hrcscan deploy: " << w << "\n";
    } catch (const RealtimeError& e) {
      std::cerr << "hrcscan deploy: " << e.what() << "\n";
      return 2;
    }
    // Which gains run, whatever --quiet says: with a latency schedule, the set for this latency.
    const std::string gains_line = gains_in_use(cfg);
    std::cerr << "hrcscan deploy: " << gains_line << "\n";
    if (const std::string margin = stability_margin_in_use(cfg, timing); !margin.empty())
      std::cerr << "hrcscan deploy: " << margin << "\n";
    // The live view reads the tick log's ring (attached below), never the control thread's
    // state; a bad address, a port in use or a missing token file is bad input (exit 2).
    std::unique_ptr<live::LiveServer> live_server;
    if (live_.enabled()) live_server = live_.start("deploy", config_, cfg.period_s);

    DeployDevices devices(cfg);  // reads the URDF: InputError on a bad file
    // A second Ctrl-C while the first one's stop is under way: `stop` now, then exit
    // (never after `devices` is gone: the action is cleared first).
    guard.on_second_interrupt([&devices] { devices.robot().hold(); });
    struct ClearSecondInterrupt {
      InterruptGuard& guard;
      ~ClearSecondInterrupt() { guard.on_second_interrupt({}); }
    } clear_second_interrupt{guard};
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
    const int log_fd = ::open(cfg.log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (log_fd < 0) {
      std::cerr << "hrcscan deploy: cannot write the tick log " << cfg.log_path << ": " << std::strerror(errno) << "\n";
      return 1;
    }
    std::unique_ptr<TickLogThread> log;
    try {
      log = std::make_unique<TickLogThread>(log_fd, cfg.log_path.string(),
                                            static_cast<std::size_t>(cfg.realtime.log_ring_ticks));
    } catch (const std::runtime_error& e) {
      std::cerr << "hrcscan deploy: tick log: " << e.what() << "\n";
      return 1;
    }
    // The status line: a lossy reader of the log's ring on a thread of its own, so that a
    // paused terminal (Ctrl-S) or a stalled pipe blocks it alone, never the log writer.
    const bool tty = isatty(STDERR_FILENO) != 0;
    const char* mode = cfg.controller.mode == ControlMode::kHybrid ? "hybrid" : "teleop";
    std::unique_ptr<TickStatusThread> status_line;
    if (!quiet_) {
      const auto every = std::chrono::milliseconds(static_cast<long>((tty ? 5 : 50) * cfg.period_s * 1e3));
      status_line = std::make_unique<TickStatusThread>(log->ring(), every, [tty, mode](const TickRecord& r) {
        std::fprintf(stderr, "%st %8.2f s  Fz %7.2f N (fd %5.1f)  mode %s %s%s  safety %s  late %.2f ms%s",
                     tty ? "\r" : "", r.in.t, r.out.external_SS.force.z(), r.out.desired_force_n, mode,
                     r.out.in_contact ? "contact" : "free", r.in.haptic.button ? " clutch" : "",
                     safety_reason_name(r.out.safety), r.timing.lateness_s * 1e3, tty ? "   " : "\n");
      });
    }

    // Stopped before the ring (in `log`) and the drivers it reads go away.
    struct LiveStop {
      live::LiveServer* server;
      ~LiveStop() {
        if (server) server->stop();
      }
    } live_stop{live_server.get()};
    if (live_server) {
      // Per frame, on a server thread: lock-free copies, never the mutex the control thread's read() takes.
      live_server->attach(log->ring(), [&ft, &haptic](live::LiveCounters& c) {
        c.ft_records_dropped = ft.stats().dropped;
        c.haptic_packets_lost = haptic->counts().lost;
      });
    }

    SessionOptions options;
    options.period_s = cfg.period_s;
    options.duration_s = cfg.duration_s;
    options.end_on_stop = true;
    options.max_consecutive_overruns = cfg.realtime.max_consecutive_overruns;
    options.watchdog_periods = cfg.realtime.watchdog_periods;
    if (cfg.realtime.enabled) {
      // One above the control thread: a control thread spinning at its priority cannot starve it.
      // (It inherits this thread's blocked signals like every other.)
      const int watchdog_priority = cfg.realtime.priority + 1;
      options.watchdog_thread_init = [watchdog_priority] { set_thread_fifo(watchdog_priority); };
    }
    Session session(robot, ft, *haptic, clock, controller, options);
    session.set_sink(log.get());

    // This (the control) thread takes its priority last: the writer and the drivers'
    // threads, started above, stay SCHED_OTHER.
    try {
      for (const auto& w : enter_realtime(cfg.realtime)) std::cerr << "hrcscan deploy: " << w << "\n";
    } catch (const RealtimeError& e) {
      std::cerr << "hrcscan deploy: " << e.what() << "\n";
      devices.close();
      if (status_line) status_line->stop();
      log->finish();
      return 2;
    }
    status(std::string("running (Ctrl-C stops safely)") + (cfg.realtime.enabled ? ", real-time" : "") +
           "; tick log " + cfg.log_path.string());
    // The server cannot disturb the loop (SCHED_IDLE, lock-free reads); a browser on this
    // machine can, unless the loop runs SCHED_FIFO (README, "Watching a scan live").
    if (live_server && !cfg.realtime.enabled)
      status("live view: a browser on this machine competes with the control thread for the CPU; "
             "--realtime keeps the loop ahead of it (or watch from another machine, --live-token)");
    const SessionResult result = session.run(&guard.flag());
    devices.close();
    if (status_line) status_line->stop();  // its last line before the summary
    const TickLogStats& log_stats = log->finish();
    if (!robot.hold_report().empty()) status("robot hold: " + robot.hold_report());
    const drivers::NetFtStats fs = ft.stats();
    const drivers::HapticUdpStats hs = haptic->stats();
    DeployRunExtras extras;
    extras.interrupted_by = result.interrupted ? guard.signal_name() : "";
    extras.realtime = cfg.realtime.enabled;
    extras.gains = gains_line;
    extras.log = &log_stats;
    extras.ft = &fs;
    extras.haptic = &hs;
    const std::filesystem::path summary_path = deploy_summary_path(cfg.log_path);
    try {
      write_deploy_summary(summary_path, result, cfg.period_s, cfg.log_path, extras);
    } catch (const std::exception& e) {
      std::cerr << "hrcscan deploy: cannot write the summary " << summary_path << ": " << e.what() << "\n";
    }
    if (tty && !quiet_) std::fputc('\n', stderr);

    std::fprintf(stderr,
                 "hrcscan deploy: %ld ticks (%.2f s); F/T %ld records, %ld dropped, %ld out of order; "
                 "haptic %ld packets, %ld lost, %ld rejected (%ld bad MAC, %ld replayed, %ld out of order, "
                 "%ld truncated, %ld unsigned, %ld new session refused), %ld malformed, %ld restarts%s%s\n",
                 result.ticks, static_cast<double>(result.ticks) * cfg.period_s, fs.records, fs.dropped,
                 fs.out_of_order, hs.packets, hs.lost, hs.rejected(), hs.bad_mac, hs.replayed, hs.out_of_order,
                 hs.truncated, hs.unauthenticated, hs.session_refused, hs.malformed, hs.restarts,
                 overrides.empty() ? "" : "; ran with ", overrides.c_str());
    std::fprintf(stderr,
                 "hrcscan deploy: tick lateness p50 %.3f ms, p99 %.3f ms, max %.3f ms; %ld overruns, %ld ticks "
                 "skipped; log %ld rows written, %ld dropped\n",
                 log_stats.lateness_p50_s * 1e3, log_stats.lateness_p99_s * 1e3, log_stats.lateness_max_s * 1e3,
                 result.overrun_ticks, result.skipped_ticks, log_stats.rows_written, log_stats.rows_dropped);
    if (result.stop != SafetyReason::kOk) {
      std::cerr << "hrcscan deploy: stopped: " << result.reason << "\n";
      return 1;
    }
    if (!log_stats.error.empty()) {  // e.g. fsync or close failed after a clean run
      std::cerr << "hrcscan deploy: tick log: " << log_stats.error << "\n";
      return 1;
    }
    if (result.interrupted) {
      const std::string sig = guard.signal_name();
      std::cerr << "hrcscan deploy: interrupted (" << (sig.empty() || sig == "SIGINT" ? "Ctrl-C" : sig)
                << "): stopped safely\n";
    } else {
      std::cerr << "hrcscan deploy: done\n";
    }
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
  bool realtime_ = false;
  bool clear_alarm_ = false;
  DeployChoices choices_;
  LiveOptions live_;
};

HRCSCAN_REGISTER_VERB(DeployVerb, "deploy", "Run the controller on the Elite robot, Net F/T and haptic master")

}  // namespace hrcscan::cli
