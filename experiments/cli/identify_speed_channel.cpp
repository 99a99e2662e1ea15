// The speed steps through the deploy file's Elite robot (identification/speed_collection.hpp),
// the fit, and the timing file with what it was measured from.

#include "experiments/cli/identify_speed_channel.hpp"

#include <cstdio>
#include <ctime>
#include <sstream>

#include "core/config/robot_timing_file.hpp"
#include "core/io/atomic_file.hpp"
#include "experiments/cli/interrupt_guard.hpp"
#include "core/deploy/deploy_devices.hpp"
#include "identification/speed_channel_fit.hpp"

namespace hrcscan::cli {

int identify_speed_channel(deploy::DeployConfig cfg, const SpeedIdentifyOptions& options) {
  cfg.robot.command_channel = CommandChannel::kSpeed;
  cfg.robot.speed_from_measured = false;  // the twist is the step between the plan's targets
  identification::SpeedStepOptions o = options.steps;
  o.period_s = cfg.period_s;
  const std::vector<double> plan_v = identification::plan_speed_steps(o);
  deploy::DeployDevices devices(cfg);
  drivers::EliteRobot& robot = devices.robot();
  devices.connect_robot(
      [](const std::string& text) { std::fprintf(stderr, "hrcscan identify-latency: %s\n", text.c_str()); });
  std::fprintf(stderr,
               "hrcscan identify-latency: speed channel: %zu commands (%.1f s): steps of +-%.3g mm/s along %c of the "
               "base, acc %.3g m/s^2, t %.3g s\n",
               plan_v.size(), static_cast<double>(plan_v.size()) * o.period_s, o.speed_m_s * 1e3, "xyz"[o.axis],
               cfg.robot.speed_acc_m_s2, cfg.robot.speed_t_s);
  const identification::SpeedRecording rec = collect_interruptibly(robot, [&](RobotInterface& r) {
    return identification::collect_speed_steps(r, devices.clock(), plan_v, o, cfg.robot.speed_acc_m_s2,
                                               cfg.robot.speed_t_s);
  });
  devices.close();

  const identification::SpeedFit fit = identification::fit_speed_channel(rec.steps, rec.measured);
  std::fprintf(stderr,
               "hrcscan identify-latency: speed channel delay %.4f s, acceleration %.4f m/s^2%s (fit residual %.4f "
               "mm RMS over %zu monitor samples)\n",
               fit.delay_s, fit.acc_m_s2,
               fit.acc_at_command ? " (= the commanded acc: the arm's limit is not below it)" : "",
               fit.residual_rms_m * 1e3, fit.samples);
  identification::accept_speed_fit(fit, o);
  const RobotTiming timing =
      identification::speed_timing(fit, cfg.robot.speed_arot_rad_s2, cfg.robot.speed_t_s, cfg.robot.lookahead_s);
  std::ostringstream text;
  const std::time_t now = std::time(nullptr);
  char date[32];
  std::strftime(date, sizeof(date), "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&now));
  char line[900];
  std::snprintf(
      line, sizeof(line),
      "# Robot timing measured by hrcscan identify-latency --channel speed --robot %s (%s).\n"
      "# speed_delay_s, speed_acc_m_s2: the speed-channel model's least-squares fit\n"
      "#   (identification/speed_channel_fit.hpp) over %zu monitor samples of speed steps of +-%.3g mm/s\n"
      "#   along %c (commanded acc %.3g m/s^2%s); residual %.4f mm RMS. Both transports are in the delay.\n"
      "# speed_arot_rad_s2, speed_t_s: the deploy file's (not measured). The TT keys: defaults (not probed).\n",
      options.robot_option.c_str(), date, fit.samples, o.speed_m_s * 1e3, "xyz"[o.axis], rec.steps.acc_m_s2,
      fit.acc_at_command ? ": the fit reached it, so the arm's limit is at least that" : "", fit.residual_rms_m * 1e3);
  text << line << robot_timing_yaml(timing);
  write_file_atomically(options.out, text.str());
  std::fprintf(stderr, "hrcscan identify-latency: wrote %s (speed_delay_s %.4f, speed_acc_m_s2 %.4f)\n",
               options.out.c_str(), timing.speed_delay_s, timing.speed_acc_m_s2);
  return 0;
}

}  // namespace hrcscan::cli
