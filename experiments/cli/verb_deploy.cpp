// hrcscan deploy: the controller on the real hardware — an Elite EC arm, an
// ATI Net F/T and a haptic master feeding the haptic UDP packet — over the
// same Session that runs in simulation, on a real-time loop (absolute-time
// ticks, overruns skipped and bounded, a watchdog; `--realtime`: SCHED_FIFO,
// mlockall, CPU affinity). The tick log and the live status line are written by
// a thread of their own from a ring of preallocated records, never by the
// control thread; `--live` serves a browser view that reads the same ring
// (experiments/live/). The order of operations is core/deploy/deploy_run.hpp's; this
// verb parses the flags, owns the signals and the live view, and prints. Ctrl-C, SIGTERM and SIGHUP stop safely (exit 0), taken by a
// thread of their own (blocked in every other thread); a second one while stopping
// holds the robot (`stop`) and exits at once (128 + the signal); SIGPIPE is
// ignored; a fault, a protective stop, an overrun, the watchdog or a log that
// cannot be written stop with the reason (exit 1); bad input exits 2.

#include <csignal>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "core/deploy/deploy_run.hpp"
#include "experiments/cli/interrupt_guard.hpp"
#include "experiments/cli/live_options.hpp"
#include "experiments/cli/verb.hpp"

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
    app.add_option("--duration", request_.duration_s,
                   "run for this long (s; overrides the file's duration_s; 0: until Ctrl-C)")
        ->check(CLI::NonNegativeNumber);
    app.add_flag("--quiet", quiet_, "no live status line");
    app.add_flag("--realtime", realtime_,
                 "run the control thread SCHED_FIFO at realtime.priority, pinned to realtime.cpu, memory locked "
                 "(deploy.yaml `realtime:`); refused by the OS: one error line and exit 2, unless "
                 "realtime.best_effort");
    app.add_flag("--clear-alarm", clear_alarm_,
                 "clear a latched alarm or collision of the robot at start (the operator's decision, logged); "
                 "without it deploy refuses to start and names the alarm");
    app.add_flag("--no-load-compensation", request_.choices.no_load_compensation,
                 "run without a load from a parameters file: gravity and F/T bias not compensated (logged)");
    app.add_flag("--no-friction-compensation", request_.choices.no_friction_compensation,
                 "run without a friction coefficient from a parameters file: friction compensation off (logged)");
    live_.add(app);
    app.add_flag("--allow-unvalidated-gains", request_.choices.allow_unvalidated_gains,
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
    request_.config = config_;
    request_.log = log_;
    request_.params = params_;
    request_.realtime = realtime_;
    request_.clear_alarm = clear_alarm_;
    request_.quiet = quiet_;
    // The live view reads the tick log's ring, never the control thread's state.
    std::unique_ptr<live::LiveServer> live_server;
    deploy::DeployReporter reporter;
    reporter.say = [](const std::string& text) { std::cerr << "hrcscan deploy: " << text << "\n"; };
    reporter.status = reporter.say;
    if (live_.enabled()) {
      reporter.attach = [&live_server](const TickRing& ring, deploy::DeployRun& run) {
        // Per frame, on a server thread: lock-free copies, never the mutex the control thread's read() takes.
        drivers::NetFtSensor& ft = run.devices().ft();
        drivers::HapticUdpDevice& haptic = run.haptic();
        live_server->attach(ring, [&ft, &haptic](live::LiveCounters& c) {
          c.ft_records_dropped = ft.stats().dropped;
          c.haptic_packets_lost = haptic.counts().lost;
        });
      };
      reporter.detach = [&live_server] { live_server->stop(); };
    }
    // InputError or the OS's RealtimeError, before any device is touched: exit 2; a device's
    // DriverError from open(): exit 1 (main, core/io/errors.hpp).
    auto run = std::make_unique<deploy::DeployRun>(request_, reporter);
    // A bad address, a port in use or a missing token file is bad input (exit 2).
    if (live_.enabled()) live_server = live_.start("deploy", request_.config.string(), run->config().period_s);
    // A second Ctrl-C while the first one's stop is under way: `stop` now, then exit
    // (never after `run` is gone: the action is cleared first).
    guard.on_second_interrupt([&run] { run->devices().robot().hold(); });
    struct ClearSecondInterrupt {
      InterruptGuard& guard;
      ~ClearSecondInterrupt() { guard.on_second_interrupt({}); }
    } clear_second_interrupt{guard};
    run->open();
    run->set_interrupted_by([&guard] { return std::string(guard.signal_name()); });
    return run->run(&guard.flag());
  }

 private:
  deploy::DeployRequest request_;  // the flags' values, in the deploy's own terms
  std::string config_, log_;
  std::vector<std::string> params_;
  bool quiet_ = false;
  bool realtime_ = false;
  bool clear_alarm_ = false;
  LiveOptions live_;
};

HRCSCAN_REGISTER_VERB(DeployVerb, "deploy", "Run the controller on the Elite robot, Net F/T and haptic master")

}  // namespace hrcscan::cli
