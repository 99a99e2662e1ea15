// The speed steps: the TCP at rest, then +v along one RB axis for hold_s, at rest, −v, at rest
// (repeated), each tick a target one period further at the step's speed, which EliteRobot's
// speed channel turns into moveBySpeedl with exactly that speed; then the fit. The arm ends
// where it started (equal steps up and down).

#include "experiments/cli/identify_speed_channel.hpp"

#include <cmath>
#include <cstdio>
#include <ctime>
#include <sstream>
#include <stdexcept>

#include "core/config/robot_timing_file.hpp"
#include "core/io/atomic_file.hpp"
#include "experiments/cli/interrupt_guard.hpp"
#include "core/deploy/deploy_devices.hpp"
#include "identification/latency_collection.hpp"
#include "identification/speed_channel_fit.hpp"

namespace hrcscan::cli {

int identify_speed_channel(deploy::DeployConfig cfg, const SpeedIdentifyOptions& o) {
  cfg.robot.command_channel = CommandChannel::kSpeed;
  cfg.robot.speed_from_measured = false;  // the twist is the step between the plan's targets
  const double T = cfg.period_s;
  const auto ticks = [&](double s) { return std::max(1, static_cast<int>(std::ceil(s / T - 1e-9))); };
  std::vector<double> plan_v;
  for (int i = 0; i < ticks(0.3); ++i) plan_v.push_back(0.0);
  for (int r = 0; r < o.repeats; ++r) {
    for (const double v : {o.speed_m_s, 0.0, -o.speed_m_s, 0.0})
      for (int i = 0; i < ticks(o.hold_s); ++i) plan_v.push_back(v);
  }
  deploy::DeployDevices devices(cfg);
  drivers::EliteRobot& robot = devices.robot();
  devices.connect_robot(
      [](const std::string& text) { std::fprintf(stderr, "hrcscan identify-latency: %s\n", text.c_str()); });
  std::fprintf(stderr,
               "hrcscan identify-latency: speed channel: %zu commands (%.1f s): steps of +-%.3g mm/s along %c of the "
               "base, acc %.3g m/s^2, t %.3g s\n",
               plan_v.size(), static_cast<double>(plan_v.size()) * T, o.speed_m_s * 1e3, "xyz"[o.axis],
               cfg.robot.speed_acc_m_s2, cfg.robot.speed_t_s);
  identification::SpeedSteps steps;
  steps.acc_m_s2 = cfg.robot.speed_acc_m_s2;
  steps.hold_s = cfg.robot.speed_t_s;
  identification::PositionSeries meas;
  collect_interruptibly(robot, [&](RobotInterface& r) {
    drivers::WallClock& clock = devices.clock();
    RobotState s;
    double last_stamp = -1.0;
    const auto poll = [&] {
      if (!r.read_state(s)) throw std::runtime_error("robot: " + r.last_error());
      if (s.stamp_s != last_stamp) {
        last_stamp = s.stamp_s;
        meas.t_s.push_back(s.stamp_s);
        meas.x_m.push_back(s.tcp_RB.p[o.axis]);
      }
    };
    poll();
    Pose target = s.tcp_RB;
    const double t0 = clock.now() + T;
    for (std::size_t k = 0; k < plan_v.size(); ++k) {
      identification::poll_until(clock, t0 + static_cast<double>(k) * T, poll);
      target.p[o.axis] += plan_v[k] * T;
      if (!r.send_target(target)) throw std::runtime_error("robot: " + r.last_error());
      steps.sent_s.push_back(clock.now());
      steps.v_m_s.push_back(plan_v[k]);
    }
    // At rest at the end: the last command's t and then some.
    const double end = clock.now() + cfg.robot.speed_t_s + 0.3;
    while (clock.now() < end) {
      poll();
      clock.sleep_until(clock.now() + 0.001);
    }
    return 0;
  });
  devices.close();

  const identification::SpeedFit fit = identification::fit_speed_channel(steps, meas);
  std::fprintf(stderr,
               "hrcscan identify-latency: speed channel delay %.4f s, acceleration %.4f m/s^2%s (fit residual %.4f "
               "mm RMS over %zu monitor samples)\n",
               fit.delay_s, fit.acc_m_s2,
               fit.acc_at_command ? " (= the commanded acc: the arm's limit is not below it)" : "",
               fit.residual_rms_m * 1e3, fit.samples);
  if (fit.samples < 50)
    throw std::runtime_error("only " + std::to_string(fit.samples) + " monitor samples: nothing written");
  // The steps move the arm by speed × hold: a model that misses by a fifth of that explains nothing.
  if (fit.residual_rms_m > 0.2 * o.speed_m_s * o.hold_s)
    throw std::runtime_error("the speed-channel model does not explain the motion (residual " +
                             std::to_string(fit.residual_rms_m * 1e3) + " mm RMS): nothing written");
  RobotTiming timing;
  timing.command_channel = CommandChannel::kSpeed;
  timing.speed_delay_s = fit.delay_s;
  timing.speed_acc_m_s2 = fit.acc_m_s2;
  timing.speed_arot_rad_s2 = cfg.robot.speed_arot_rad_s2;
  timing.speed_t_s = cfg.robot.speed_t_s;
  timing.lookahead_s = cfg.robot.lookahead_s;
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
      o.robot_option.c_str(), date, fit.samples, o.speed_m_s * 1e3, "xyz"[o.axis], steps.acc_m_s2,
      fit.acc_at_command ? ": the fit reached it, so the arm's limit is at least that" : "", fit.residual_rms_m * 1e3);
  text << line << robot_timing_yaml(timing);
  write_file_atomically(o.out, text.str());
  std::fprintf(stderr, "hrcscan identify-latency: wrote %s (speed_delay_s %.4f, speed_acc_m_s2 %.4f)\n", o.out.c_str(),
               timing.speed_delay_s, timing.speed_acc_m_s2);
  return 0;
}

}  // namespace hrcscan::cli
