// hrcscan identify-latency: measure the command latency of the Elite robot of a
// deploy file. Streams small joint steps (up, back, down, back) and a ramp (up
// and back) on the chosen joints through the EliteRobot driver, records what
// was commanded (send time, joints) and what the monitor reported (frame
// stamp, joints), fits the delay of the TT model and the ramp's lag
// (identification/latency_fit.hpp) and writes the timing block
// (core/config/robot_timing_file.hpp) with lookahead_s from the fit. The arm
// ends where it started. Ctrl-C holds it and writes nothing.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "core/config/robot_timing_file.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/input_error.hpp"
#include "experiments/cli/identify_speed_channel.hpp"
#include "experiments/cli/interrupt_guard.hpp"
#include "experiments/cli/verb.hpp"
#include "core/deploy/deploy_devices.hpp"
#include "identification/latency_fit.hpp"

namespace hrcscan::cli {

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

/// The streamed joint targets, one per control period, and where the ramps are.
struct LatencyPlan {
  std::vector<JointVector> targets;
  struct Ramp {
    int joint;                ///< 0-based
    std::size_t first, last;  ///< target indices: the hold before the ramp .. its end
    std::size_t window_end;   ///< measured samples until this target's send time belong to it
  };
  std::vector<Ramp> ramps;
};

struct PlanOptions {
  std::vector<int> joints;  ///< 0-based
  double step_rad = 1.0 * kDeg;
  double ramp_rad = 3.0 * kDeg;
  double ramp_speed_rad_s = 3.0 * kDeg;
  double settle_s = 0.3;
  double hold_s = 0.5;
  double period_s = 0.02;
};

LatencyPlan plan_latency_moves(const JointVector& q0, const PlanOptions& o) {
  LatencyPlan plan;
  const auto ticks = [&](double s) { return std::max(1, static_cast<int>(std::ceil(s / o.period_s - 1e-9))); };
  const auto hold = [&](JointVector q, int n) {  // by value: q may be an element of plan.targets
    for (int i = 0; i < n; ++i) plan.targets.push_back(q);
  };
  hold(q0, ticks(o.settle_s));
  for (const int j : o.joints) {
    JointVector up = q0, down = q0;
    up[j] += o.step_rad;
    down[j] -= o.step_rad;
    for (const JointVector* q : std::initializer_list<const JointVector*>{&up, &q0, &down, &q0})
      hold(*q, ticks(o.hold_s));
    const int n = ticks(o.ramp_rad / o.ramp_speed_rad_s);
    for (const double sign : {1.0, -1.0}) {
      LatencyPlan::Ramp ramp{j, plan.targets.size() - 1, 0, 0};
      for (int k = 1; k <= n; ++k) {
        JointVector q = q0;
        const double f = static_cast<double>(k) / n;
        q[j] += o.ramp_rad * (sign > 0 ? f : 1.0 - f);
        plan.targets.push_back(q);
      }
      ramp.last = plan.targets.size() - 1;
      hold(plan.targets.back(), ticks(o.hold_s));
      ramp.window_end = plan.targets.size() - 1;
      plan.ramps.push_back(ramp);
    }
  }
  return plan;
}

/// The p-quantile (0–1) of `v` (copied).
double quantile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<long>(std::floor(p * static_cast<double>(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[static_cast<std::size_t>(k)];
}

/// Median spacing of increasing stamps (s).
double median_interval(const std::vector<double>& t) {
  std::vector<double> d;
  for (std::size_t i = 1; i < t.size(); ++i) d.push_back(t[i] - t[i - 1]);
  if (d.empty()) return 0.0;
  std::nth_element(d.begin(), d.begin() + static_cast<long>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

}  // namespace

class IdentifyLatencyVerb final : public Verb {
 public:
  void setup(CLI::App& app) override {
    app.add_option("--robot", robot_,
                   "deploy YAML (e.g. a copy of data/deploy/loopback.yaml): its Elite robot (the F/T and haptic "
                   "sections are not used). Put the arm in free space first: it turns the chosen joints by a few "
                   "degrees about where it stands and returns there")
        ->required();
    app.add_option("--out", out_, "timing YAML to write (a `timing:` block; give it to deploy as timing_file)")
        ->required();
    app.add_option("--joints", joints_, "joints to move, 1-based, comma-separated")
        ->delimiter(',')
        ->capture_default_str();
    app.add_option("--step-deg", step_deg_, "step size (deg; reached in one control period)")->capture_default_str();
    app.add_option("--ramp-deg", ramp_deg_, "ramp amplitude (deg)")->capture_default_str();
    app.add_option("--ramp-speed-deg-s", ramp_speed_deg_s_, "ramp speed (deg/s)")->capture_default_str();
    app.add_option("--channel", channel_,
                   "tt: joint steps and a ramp through transparent transmission; speed: TCP speed steps through "
                   "moveBySpeedl (the speed channel's delay and acceleration limit)")
        ->check(CLI::IsMember({"tt", "speed"}))
        ->capture_default_str();
    app.add_option("--speed-mm-s", speed_mm_s_, "--channel speed: the step's speed (mm/s)")->capture_default_str();
    app.add_option("--axis", axis_, "--channel speed: the base axis the steps move along")
        ->check(CLI::IsMember({"x", "y", "z"}))
        ->capture_default_str();
    app.add_option("--hold", hold_s_, "hold after each move (s; default 2 x robot.lookahead_s + 0.3)")
        ->check(CLI::PositiveNumber);
  }

  int run() override {
    deploy::DeployConfig cfg = deploy::load_robot_option_config(robot_);
    if (channel_ == "speed") {
      if (!(speed_mm_s_ > 0.0 && speed_mm_s_ <= 100.0))
        throw InputError("--speed-mm-s", "expected a speed in (0, 100] mm/s");
      SpeedIdentifyOptions so;
      so.robot_option = robot_;
      so.out = out_;
      so.speed_m_s = speed_mm_s_ * 1e-3;
      if (hold_s_ > 0.0) so.hold_s = hold_s_;
      so.axis = axis_ == "x" ? 0 : axis_ == "y" ? 1 : 2;
      return identify_speed_channel(cfg, so);
    }
    PlanOptions po;
    po.period_s = cfg.period_s;
    po.step_rad = step_deg_ * kDeg;
    po.ramp_rad = ramp_deg_ * kDeg;
    po.ramp_speed_rad_s = ramp_speed_deg_s_ * kDeg;
    po.hold_s = hold_s_ > 0.0 ? hold_s_ : 2.0 * cfg.robot.lookahead_s + 0.3;
    if (!(step_deg_ > 0.0 && step_deg_ <= 10.0)) throw InputError("--step-deg", "expected a step in (0, 10] deg");
    if (!(ramp_deg_ > 0.0 && ramp_deg_ <= 20.0)) throw InputError("--ramp-deg", "expected an amplitude in (0, 20] deg");
    if (!(ramp_speed_deg_s_ > 0.0)) throw InputError("--ramp-speed-deg-s", "expected a positive speed");
    if (joints_.empty()) throw InputError("--joints", "expected at least one joint");
    for (const int j : joints_) {
      if (j < 1 || j > 6) throw InputError("--joints", "expected joints 1-6, got " + std::to_string(j));
      po.joints.push_back(j - 1);
    }

    deploy::DeployDevices devices(cfg);  // reads the URDF: InputError on a bad file
    drivers::EliteRobot& robot = devices.robot();
    // Half the speed the driver allows (it refuses a faster IK step and stops).
    for (const int j : po.joints) {
      const double v = robot.chain().joints()[static_cast<std::size_t>(j)].velocity_rad_s;
      const double limit = 0.5 * (v > 0.0 ? v : 3.0) * cfg.robot.max_joint_speed_fraction;
      if (po.step_rad / po.period_s > limit) {
        char text[200];
        std::snprintf(text, sizeof(text),
                      "a step of %g deg in one period (%g s) turns joint %d at %.3f rad/s, more than half its speed "
                      "limit x max_joint_speed_fraction (%.3f rad/s)",
                      step_deg_, po.period_s, j + 1, po.step_rad / po.period_s, limit);
        throw InputError("--step-deg", text);
      }
      if (po.ramp_rad > 0.0 && po.ramp_speed_rad_s > limit)
        throw InputError("--ramp-speed-deg-s", "faster than half the speed limit of joint " + std::to_string(j + 1));
    }

    devices.connect_robot([](const std::string& text) { std::cerr << "hrcscan identify-latency: " << text << "\n"; });
    const RobotState start = devices.read_robot_state();
    for (const int j : po.joints) {
      const auto& joint = robot.chain().joints()[static_cast<std::size_t>(j)];
      const double lo = start.q[j] - po.step_rad, hi = start.q[j] + std::max(po.step_rad, po.ramp_rad);
      if (joint.upper_rad > joint.lower_rad && (lo < joint.lower_rad || hi > joint.upper_rad))
        throw std::runtime_error("joint " + std::to_string(j + 1) + " at " + std::to_string(start.q[j]) +
                                 " rad: the moves would leave its limits [" + std::to_string(joint.lower_rad) + ", " +
                                 std::to_string(joint.upper_rad) + "] rad; move the arm first (nothing written)");
    }
    const LatencyPlan plan = plan_latency_moves(start.q, po);
    std::fprintf(stderr,
                 "hrcscan identify-latency: %zu targets (%.1f s): steps of +-%.3g deg and a %.3g deg ramp at %.3g "
                 "deg/s on joint(s)",
                 plan.targets.size(), static_cast<double>(plan.targets.size()) * po.period_s, step_deg_, ramp_deg_,
                 ramp_speed_deg_s_);
    for (const int j : joints_) std::fprintf(stderr, " %d", j);
    std::fprintf(stderr, "; TT lookahead %.3f s\n", cfg.robot.lookahead_s);

    std::vector<double> sent_t, late_s, meas_t;  // late_s: each send behind its slot on the period grid
    std::vector<JointVector> meas_q;
    collect_interruptibly(robot, [&](RobotInterface& r) {
      drivers::WallClock& clock = devices.clock();
      const auto tcp_of = [&](const JointVector& q) {
        const Pose tip = robot.chain().fk(Eigen::VectorXd(q));
        const Pose& tool = robot.options().tool_in_tip;
        Pose tcp;
        tcp.q = (tip.q * tool.q).normalized();
        tcp.p = tip.p + tip.q * tool.p;
        return tcp;
      };
      RobotState s;
      double last_stamp = -1.0;
      const auto poll = [&] {
        if (!r.read_state(s)) throw std::runtime_error("robot: " + r.last_error());
        if (s.stamp_s != last_stamp) {
          last_stamp = s.stamp_s;
          meas_t.push_back(s.stamp_s);
          meas_q.push_back(s.q);
        }
      };
      const double t0 = clock.now() + po.period_s;
      for (std::size_t k = 0; k < plan.targets.size(); ++k) {
        const double due = t0 + static_cast<double>(k) * po.period_s;
        for (;;) {  // the monitor's 8 ms frames, each caught: poll every millisecond until the tick
          poll();
          const double now = clock.now();
          if (now >= due) break;
          clock.sleep_until(std::min(due, now + 0.001));
        }
        if (!r.send_target(tcp_of(plan.targets[k]))) throw std::runtime_error("robot: " + r.last_error());
        sent_t.push_back(clock.now());
        late_s.push_back(sent_t.back() - due);
      }
      // The plan ends holding the start for hold_s (> the lookahead): the return has played by now.
      // Then the TT probe, harmless in free space with the arm still: a brake (the clear deploy
      // sends at the touch) and holding targets for a while; the driver reads TT's state after the
      // clear and, if it ended TT, initialises it again (what deploy will meet).
      if (!r.brake()) throw std::runtime_error("robot: the TT probe's clear: " + r.last_error());
      const double probe_end = clock.now() + std::max(1.0, 2.0 * cfg.robot.lookahead_s + 0.5);
      for (double due = clock.now() + po.period_s; due < probe_end; due += po.period_s) {
        poll();
        clock.sleep_until(due);
        if (!r.send_target(tcp_of(start.q))) throw std::runtime_error("robot: " + r.last_error());
      }
      poll();
      return 0;
    });
    const bool clear_ends = robot.tt_clears_ended() > 0;
    const int state_after_init = robot.state_after_init();
    const double reinit_s = robot.last_reinit_s();
    char reinit[64] = "";
    if (clear_ends) std::snprintf(reinit, sizeof(reinit), " (set up again after %.3f s)", reinit_s);
    std::fprintf(stderr, "hrcscan identify-latency: TT behaviour: a clear %s TT%s; robot state %d right after init\n",
                 clear_ends ? "ends" : "keeps", reinit, state_after_init);
    devices.close();

    // The fits, on the moved joints only.
    using namespace identification;
    const auto cols = static_cast<Eigen::Index>(po.joints.size());
    JointSeries cmd, meas;
    cmd.t_s = sent_t;
    cmd.q.resize(static_cast<Eigen::Index>(sent_t.size()), cols);
    for (std::size_t k = 0; k < sent_t.size(); ++k)
      for (Eigen::Index c = 0; c < cols; ++c)
        cmd.q(static_cast<Eigen::Index>(k), c) = plan.targets[k][po.joints[static_cast<std::size_t>(c)]];
    meas.t_s = meas_t;
    meas.q.resize(static_cast<Eigen::Index>(meas_t.size()), cols);
    for (std::size_t i = 0; i < meas_t.size(); ++i)
      for (Eigen::Index c = 0; c < cols; ++c)
        meas.q(static_cast<Eigen::Index>(i), c) = meas_q[i][po.joints[static_cast<std::size_t>(c)]];
    Eigen::RowVectorXd q_start(cols);
    for (Eigen::Index c = 0; c < cols; ++c) q_start[c] = start.q[po.joints[static_cast<std::size_t>(c)]];
    const DelayFit delay = fit_tt_delay(cmd, q_start, meas, po.period_s);

    std::vector<RampSegment> segments;
    for (const auto& ramp : plan.ramps) {
      RampSegment seg;
      for (std::size_t k = ramp.first; k <= ramp.last; ++k) {
        seg.command_t_s.push_back(sent_t[k]);
        seg.command_q.push_back(plan.targets[k][ramp.joint]);
      }
      for (std::size_t i = 0; i < meas_t.size(); ++i) {
        if (meas_t[i] < sent_t[ramp.first] || meas_t[i] > sent_t[ramp.window_end]) continue;
        seg.measured_t_s.push_back(meas_t[i]);
        seg.measured_q.push_back(meas_q[i][ramp.joint]);
      }
      segments.push_back(std::move(seg));
    }
    const RampLagFit lag = fit_ramp_lag(segments);
    const double frame_s = median_interval(meas_t);
    // Late sends build a TT backlog (due_k = max(s_k + d, due_(k−1) + t)): the ramp lag is d plus it.
    // The timing block models that as arrival jitter, uniform in [0, jitter_s], whose backlog tends to
    // jitter_s: the sends' whole spread (the backlog is set by the latest send, not a typical one).
    const double jitter_s = std::clamp(quantile(late_s, 1.0) - quantile(late_s, 0.0), 0.0, 0.5);
    std::fprintf(stderr,
                 "hrcscan identify-latency: command delay %.4f s (TT-model fit, residual %.4f mrad RMS, %zu monitor "
                 "samples); ramp lag %.4f s (+- %.4f s RMS, %zu samples: the delay plus the TT backlog of late "
                 "sends); send jitter %.4f s (max - min lateness); monitor frames every %.4f s\n",
                 delay.delay_s, delay.residual_rms * 1e3, delay.samples, lag.lag_s, lag.residual_rms_s, lag.samples,
                 jitter_s, frame_s);

    // What the fit must satisfy before it is believed.
    if (delay.samples < 50)
      throw std::runtime_error("only " + std::to_string(delay.samples) + " monitor samples: nothing written");
    if (delay.residual_rms > 0.25 * po.step_rad)
      throw std::runtime_error("the TT model does not explain the motion (residual " +
                               std::to_string(delay.residual_rms * 1e3) + " mrad RMS for steps of " +
                               std::to_string(po.step_rad * 1e3) + " mrad): nothing written");
    if (delay.delay_s < kMinLookaheadS || delay.delay_s > kMaxLookaheadS)
      throw std::runtime_error("the fitted delay " + std::to_string(delay.delay_s) +
                               " s is outside the lookahead range the timing block accepts [0.01, 1] s: nothing "
                               "written");

    RobotTiming timing;
    timing.lookahead_s = delay.delay_s;
    if (frame_s >= 1e-4 && frame_s <= 1.0) timing.monitor_period_s = frame_s;
    timing.jitter_s = jitter_s;
    timing.tt_clear_ends = clear_ends;
    if (clear_ends && std::isfinite(reinit_s)) timing.tt_reinit_s = std::clamp(reinit_s, 0.0, 5.0);
    timing.tt_state_after_init = state_after_init == 0 ? 0 : 3;
    std::ostringstream o;
    char line[1024];
    const std::time_t now = std::time(nullptr);
    char date[32];
    std::strftime(date, sizeof(date), "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&now));
    o << "# Robot timing measured by hrcscan identify-latency --robot " << robot_ << " (" << date << ").\n";
    o << "# lookahead_s: the TT-model delay fit (identification/latency_fit.hpp) over " << delay.samples
      << " monitor samples of joint(s)";
    for (const int j : joints_) o << " " << j;
    std::snprintf(line, sizeof(line),
                  ": steps of +-%.3g deg and a %.3g deg ramp at %.3g deg/s; residual %.4f mrad RMS.\n"
                  "#   It includes both transports (command and monitor), so monitor_age_s stays 0.\n"
                  "# Cross-check: ramp lag %.4f s (+- %.4f s RMS over %zu samples; the delay plus the TT backlog of\n"
                  "#   late sends, which jitter_s models).\n"
                  "# jitter_s: the spread (max - min) of this process's sends behind their period slots; network\n"
                  "#   jitter is not observable here. monitor_period_s: the median interval of the monitor frames.\n"
                  "# ft_period_s: not measured (default). Configured TT lookahead (robot.lookahead_s) %.3f s,\n"
                  "#   control period %.3f s.\n"
                  "# tt_clear_ends, tt_reinit_s, tt_state_after_init: a brake (tt_clear_servo_joint_buf) with the\n"
                  "#   arm still, then the driver's own check of TT's state and its re-init. tt_underflow_ends:\n"
                  "#   not probed (default false: the public evidence).\n",
                  step_deg_, ramp_deg_, ramp_speed_deg_s_, delay.residual_rms * 1e3, lag.lag_s, lag.residual_rms_s,
                  lag.samples, cfg.robot.lookahead_s, po.period_s);
    o << line << robot_timing_yaml(timing);
    write_file_atomically(out_, o.str());
    std::fprintf(stderr, "hrcscan identify-latency: wrote %s (lookahead_s %.4f)\n", out_.c_str(), timing.lookahead_s);
    return 0;
  }

 private:
  std::string robot_, out_;
  std::vector<int> joints_{6};
  double step_deg_ = 1.0;
  double ramp_deg_ = 3.0;
  double ramp_speed_deg_s_ = 3.0;
  double hold_s_ = -1.0;
  std::string channel_ = "tt";
  double speed_mm_s_ = 20.0;
  std::string axis_ = "z";
};

HRCSCAN_REGISTER_VERB(IdentifyLatencyVerb, "identify-latency",
                      "Measure the robot's command latency (joint steps and a ramp) and write its timing block")

}  // namespace hrcscan::cli
