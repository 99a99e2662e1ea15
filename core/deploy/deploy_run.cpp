#include "core/deploy/deploy_run.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "core/config/robot_timing_file.hpp"
#include "core/deploy/deploy_summary.hpp"
#include "core/deploy/ft_free_space_check.hpp"
#include "core/deploy/realtime_setup.hpp"
#include "core/log/tick_log_thread.hpp"
#include "core/log/tick_status_thread.hpp"

namespace hrcscan::deploy {
namespace {

template <typename... Args>
std::string format(const char* fmt, Args... args) {
  const int n = std::snprintf(nullptr, 0, fmt, args...);
  std::string out(static_cast<std::size_t>(n > 0 ? n : 0), '\0');
  if (n > 0) std::snprintf(out.data(), out.size() + 1, fmt, args...);
  return out;
}

}  // namespace

DeployRun::DeployRun(const DeployRequest& request, DeployReporter reporter)
    : request_(request), reporter_(std::move(reporter)), cfg_(load_deploy_config(request.config, request.params)) {
  if (!request_.log.empty()) cfg_.log_path = request_.log;
  if (request_.duration_s >= 0.0) cfg_.duration_s = request_.duration_s;
  if (request_.realtime) cfg_.realtime.enabled = true;
  cfg_.robot.clear_alarm = request_.clear_alarm;
  // No silent defaults on the robot: the load, μ and validated gains, or the user's explicit choice.
  const RobotTiming timing = load_deploy_timing(request_.config);
  overrides_ = apply_deploy_preflight(cfg_, timing, request_.choices, request_.config.string());
  for (const auto& note : overrides_) say(note);
  // Before any device is touched: the OS's refusal is bad input (RealtimeError, exit 2).
  for (const auto& w : check_realtime(cfg_.realtime)) say(w);
  // Which gains run, whatever quiet says: with a latency schedule, the set for this latency.
  gains_line_ = gains_in_use(cfg_);
  say(gains_line_);
  approach_line_ = approach_in_use(cfg_);
  if (!approach_line_.empty()) say(approach_line_);
  // The computed margin of the force loop behind this latency (printed, not enforced).
  if (const std::string margin = stability_margin_in_use(cfg_, timing); !margin.empty()) say(margin);
  devices_ = std::make_unique<DeployDevices>(cfg_);  // stamps the drivers' epochs; reads the URDF
  controller_ = std::make_unique<HybridController>(cfg_.controller, cfg_.params);
}

DeployRun::~DeployRun() {
  if (devices_) devices_->close();
}

void DeployRun::open() {
  const char* step = "haptic device: ";
  try {
    haptic_ = std::make_unique<drivers::HapticUdpDevice>(cfg_.haptic);
    status("waiting for haptic packets on " + cfg_.haptic.bind_address + ":" + std::to_string(haptic_->port()) +
           (cfg_.haptic.key ? " (version 2, signed with haptic.key_file; release the clutch to start)"
                            : " (version 1, unsigned: loopback only)"));
    haptic_->wait_for_first();
    step = "";  // the devices name themselves
    devices_->connect([this](const std::string& text) { status(text); });
  } catch (const drivers::DriverError& e) {
    throw drivers::DriverError(step + std::string(e.what()));
  }
  if (!devices_->robot().cleared_alarm().empty())  // always said, quiet or not
    say("--clear-alarm: the operator cleared " + devices_->robot().cleared_alarm());
  check_free_space_force(*devices_, cfg_);
  opened_ = true;
}

int DeployRun::run(const std::atomic<bool>* stop) {
  if (!opened_) throw std::logic_error("DeployRun::run before open()");
  drivers::EliteRobot& robot = devices_->robot();
  drivers::NetFtSensor& ft = devices_->ft();

  if (cfg_.log_path.has_parent_path()) std::filesystem::create_directories(cfg_.log_path.parent_path());
  const int log_fd = ::open(cfg_.log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log_fd < 0) {
    say("cannot write the tick log " + cfg_.log_path.string() + ": " + std::strerror(errno));
    return 1;
  }
  std::unique_ptr<TickLogThread> log;
  try {
    log = std::make_unique<TickLogThread>(log_fd, cfg_.log_path.string(),
                                          static_cast<std::size_t>(cfg_.realtime.log_ring_ticks));
  } catch (const std::runtime_error& e) {
    say(std::string("tick log: ") + e.what());
    return 1;
  }
  // The status line: a lossy reader of the log's ring on a thread of its own, so that a
  // paused terminal (Ctrl-S) or a stalled pipe blocks it alone, never the log writer.
  const bool tty = isatty(STDERR_FILENO) != 0;
  const char* mode = cfg_.controller.mode == ControlMode::kHybrid ? "hybrid" : "teleop";
  std::unique_ptr<TickStatusThread> status_line;
  if (!request_.quiet) {
    const auto every = std::chrono::milliseconds(static_cast<long>((tty ? 5 : 50) * cfg_.period_s * 1e3));
    status_line = std::make_unique<TickStatusThread>(log->ring(), every, [tty, mode](const TickRecord& r) {
      std::fprintf(stderr, "%st %8.2f s  Fz %7.2f N (fd %5.1f)  mode %s %s%s  safety %s  late %.2f ms%s",
                   tty ? "\r" : "", r.in.t, r.out.external_SS.force.z(), r.out.desired_force_n, mode,
                   r.out.in_contact ? "contact" : "free", r.in.haptic.button ? " clutch" : "",
                   safety_reason_name(r.out.safety), r.timing.lateness_s * 1e3, tty ? "   " : "\n");
    });
  }
  // The view stops reading before the ring (in `log`) and the drivers it reads go away.
  struct Detach {
    const DeployReporter& reporter;
    bool attached = false;
    ~Detach() {
      if (attached && reporter.detach) reporter.detach();
    }
  } detach{reporter_};
  if (reporter_.attach) {
    reporter_.attach(log->ring(), *this);
    detach.attached = true;
  }

  SessionOptions options = session_options(cfg_);
  if (cfg_.realtime.enabled) {
    // One above the control thread: a control thread spinning at its priority cannot starve it.
    // (It inherits this thread's blocked signals like every other.)
    const int watchdog_priority = cfg_.realtime.priority + 1;
    options.watchdog_thread_init = [watchdog_priority] { set_thread_fifo(watchdog_priority); };
  }
  Session session(robot, ft, *haptic_, devices_->clock(), *controller_, options);
  session.set_sink(log.get());

  // This (the control) thread takes its priority last: the writer and the drivers'
  // threads, started above, stay SCHED_OTHER.
  try {
    for (const auto& w : enter_realtime(cfg_.realtime)) say(w);
  } catch (const RealtimeError& e) {
    say(e.what());
    devices_->close();
    if (status_line) status_line->stop();
    log->finish();
    return 2;
  }
  status(std::string("running (Ctrl-C stops safely)") + (cfg_.realtime.enabled ? ", real-time" : "") + "; tick log " +
         cfg_.log_path.string());
  // The view cannot disturb the loop (SCHED_IDLE, lock-free reads); a browser on this
  // machine can, unless the loop runs SCHED_FIFO (README, "Watching a scan live").
  if (reporter_.attach && !cfg_.realtime.enabled)
    status(
        "live view: a browser on this machine competes with the control thread for the CPU; "
        "--realtime keeps the loop ahead of it (or watch from another machine, --live-token)");
  const SessionResult result = session.run(stop);
  devices_->close();
  if (status_line) status_line->stop();  // its last line before the summary
  const TickLogStats& log_stats = log->finish();
  if (!robot.hold_report().empty()) status("robot hold: " + robot.hold_report());
  const drivers::NetFtStats fs = ft.stats();
  const drivers::HapticUdpStats hs = haptic_->stats();
  const std::string signal = result.interrupted && interrupted_by_ ? interrupted_by_() : "";
  DeployRunExtras extras;
  extras.interrupted_by = signal;
  extras.realtime = cfg_.realtime.enabled;
  extras.gains = gains_line_;
  extras.approach = approach_line_;
  extras.log = &log_stats;
  extras.ft = &fs;
  extras.haptic = &hs;
  const std::filesystem::path summary_path = deploy_summary_path(cfg_.log_path);
  try {
    write_deploy_summary(summary_path, result, cfg_.period_s, cfg_.log_path, extras);
  } catch (const std::exception& e) {
    say("cannot write the summary " + summary_path.string() + ": " + e.what());
  }
  if (tty && !request_.quiet) std::fputc('\n', stderr);

  std::string overrides;
  for (const auto& note : overrides_) overrides += (overrides.empty() ? "" : "; ") + note;
  say(format(
      "%ld ticks (%.2f s); F/T %ld records, %ld dropped, %ld out of order; "
      "haptic %ld packets, %ld lost, %ld rejected (%ld bad MAC, %ld replayed, %ld out of order, "
      "%ld truncated, %ld unsigned, %ld new session refused), %ld malformed, %ld restarts%s%s",
      result.ticks, static_cast<double>(result.ticks) * cfg_.period_s, fs.records, fs.dropped, fs.out_of_order,
      hs.packets, hs.lost, hs.rejected(), hs.bad_mac, hs.replayed, hs.out_of_order, hs.truncated, hs.unauthenticated,
      hs.session_refused, hs.malformed, hs.restarts, overrides.empty() ? "" : "; ran with ", overrides.c_str()));
  say(
      format("tick lateness p50 %.3f ms, p99 %.3f ms, max %.3f ms; %ld overruns, %ld ticks "
             "skipped; log %ld rows written, %ld dropped",
             log_stats.lateness_p50_s * 1e3, log_stats.lateness_p99_s * 1e3, log_stats.lateness_max_s * 1e3,
             result.overrun_ticks, result.skipped_ticks, log_stats.rows_written, log_stats.rows_dropped));
  if (result.stop != SafetyReason::kOk) {
    say("stopped: " + result.reason);
    return 1;
  }
  if (!log_stats.error.empty()) {  // e.g. fsync or close failed after a clean run
    say("tick log: " + log_stats.error);
    return 1;
  }
  if (result.interrupted) {
    say("interrupted (" + (signal.empty() || signal == "SIGINT" ? std::string("Ctrl-C") : signal) +
        "): stopped safely");
  } else {
    say("done");
  }
  return 0;
}

void DeployRun::say(const std::string& text) const {
  if (reporter_.say) reporter_.say(text);
}

void DeployRun::status(const std::string& text) const {
  if (!request_.quiet && reporter_.status) reporter_.status(text);
}

}  // namespace hrcscan::deploy
