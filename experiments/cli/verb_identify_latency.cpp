// hrcscan identify-latency: measure the command latency of the Elite robot of a
// deploy file. Streams small joint steps (up, back, down, back) and a ramp (up
// and back) on the chosen joints through the EliteRobot driver, records what
// was commanded (send time, joints) and what the monitor reported (frame
// stamp, joints), fits the delay of the TT model and the ramp's lag
// (identification/latency_fit.hpp; the plan, the collection and the rule of when a fit is
// believed are identification/latency_collection.hpp) and writes the timing block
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
#include "identification/latency_collection.hpp"

namespace hrcscan::cli {

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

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
      so.steps.speed_m_s = speed_mm_s_ * 1e-3;
      if (hold_s_ > 0.0) so.steps.hold_s = hold_s_;
      so.steps.axis = axis_ == "x" ? 0 : axis_ == "y" ? 1 : 2;
      return identify_speed_channel(cfg, so);
    }
    identification::LatencyPlanOptions po;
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
    const identification::LatencyPlan plan = identification::plan_latency_moves(start.q, po);
    std::fprintf(stderr,
                 "hrcscan identify-latency: %zu targets (%.1f s): steps of +-%.3g deg and a %.3g deg ramp at %.3g "
                 "deg/s on joint(s)",
                 plan.targets.size(), static_cast<double>(plan.targets.size()) * po.period_s, step_deg_, ramp_deg_,
                 ramp_speed_deg_s_);
    for (const int j : joints_) std::fprintf(stderr, " %d", j);
    std::fprintf(stderr, "; TT lookahead %.3f s\n", cfg.robot.lookahead_s);

    ChainWorkspace ws(robot.chain());  // tcp_of runs on this thread only
    const auto tcp_of = [&](const JointVector& q) {
      const Pose tip = robot.chain().fk(ws, Eigen::VectorXd(q));
      const Pose& tool = robot.options().tool_in_tip;
      Pose tcp;
      tcp.q = (tip.q * tool.q).normalized();
      tcp.p = tip.p + tip.q * tool.p;
      return tcp;
    };
    const identification::LatencyRecording recording = collect_interruptibly(robot, [&](RobotInterface& r) {
      return identification::collect_latency(r, devices.clock(), plan, po.period_s, tcp_of, start.q,
                                             std::max(1.0, 2.0 * cfg.robot.lookahead_s + 0.5));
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
    const identification::LatencyFits fits = identification::fit_latency_recording(plan, po, start.q, recording);
    const identification::DelayFit& delay = fits.delay;
    const identification::RampLagFit& lag = fits.lag;
    const double jitter_s = fits.jitter_s, frame_s = fits.frame_s;
    std::fprintf(stderr,
                 "hrcscan identify-latency: command delay %.4f s (TT-model fit, residual %.4f mrad RMS, %zu monitor "
                 "samples); ramp lag %.4f s (+- %.4f s RMS, %zu samples: the delay plus the TT backlog of late "
                 "sends); send jitter %.4f s (max - min lateness); monitor frames every %.4f s\n",
                 delay.delay_s, delay.residual_rms * 1e3, delay.samples, lag.lag_s, lag.residual_rms_s, lag.samples,
                 jitter_s, frame_s);

    // What the fit must satisfy before it is believed (identification/latency_collection.hpp).
    identification::accept_latency_fit(fits, po.step_rad);
    const RobotTiming timing = identification::latency_timing(fits, clear_ends, reinit_s, state_after_init);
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
