#include "core/deploy/deploy_preflight.hpp"

#include <cstdio>

#include "core/control/force_loop_margin.hpp"
#include "core/control/latency_schedule.hpp"
#include "core/io/input_error.hpp"

namespace hrcscan::deploy {

namespace {

std::string seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.4g s", s);
  return text;
}

std::string number(double x) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.4g", x);
  return text;
}

std::string range_text(const ValidatedRange& r, const char* unit) {
  char text[80];
  std::snprintf(text, sizeof(text), "[%.4g, %.4g]%s", r.min, r.max, unit);
  return text;
}

}  // namespace

std::vector<std::string> apply_deploy_preflight(DeployConfig& c, const RobotTiming& timing,
                                                const DeployChoices& choices, const std::string& deploy_file) {
  std::vector<std::string> notes, problems;

  if (choices.no_load_compensation) {
    c.params.load = LoadParameters{};
    c.params.from_file.load.clear();
    notes.push_back("no load compensation (--no-load-compensation): gravity and F/T bias are not removed");
  } else if (c.params.from_file.load.empty()) {
    problems.push_back(
        "no load section in its parameters files (identify it with `hrcscan calibrate`, then "
        "--params load.yaml; or choose --no-load-compensation)");
  }

  if (choices.no_friction_compensation) {
    c.controller.friction.enabled = false;
    notes.push_back("no friction compensation (--no-friction-compensation)");
  } else if (!c.controller.friction.enabled) {
    notes.push_back("no friction compensation (the controller configuration's friction.enabled: false)");
  } else if (c.params.from_file.friction.empty()) {
    problems.push_back(
        "no friction section in its parameters files (identify mu with `hrcscan identify-friction`, "
        "then --params friction.yaml; or choose --no-friction-compensation)");
  }

  if (timing.command_channel == CommandChannel::kSpeed) {
    // One channel: the driver's tracking model takes the delay the controller's timing has
    // (load_deploy_timing lays robot.speed_delay_s under the timing section's or file's); a
    // timing that says otherwise than robot.speed_delay_s is refused rather than one silently
    // winning, and so is the default.
    if (c.speed_delay_in_robot && timing.speed_delay_s != c.robot.speed_delay_s)
      problems.push_back("robot.speed_delay_s: is " + seconds(c.robot.speed_delay_s) +
                         " but the timing's speed_delay_s is " + seconds(timing.speed_delay_s) + ": give one of them");
    c.robot.speed_delay_s = timing.speed_delay_s;
    if (!c.speed_delay_given)
      problems.push_back(
          "the speed channel's command delay is not given, and the gains, the touch and the tracking reflex "
          "depend on it (identify it with `hrcscan identify-latency --robot <this file> --channel speed --out "
          "timing.yaml`, then timing_file: timing.yaml, or robot.speed_delay_s)");
  }
  apply_robot_timing(c.controller, timing, c.period_s);  // gains that name a reference latency are scaled to it
  const double latency = c.controller.command_latency_s;
  std::string gains_problem;
  if (c.params.from_file.gains.empty()) {
    gains_problem =
        "no gains section in its parameters files (the paper's defaults state no validated latency range; "
        "tune gains with `hrcscan tune`)";
  } else if (!c.params.gains_validated.latency_s) {
    gains_problem = "the gains of " + c.params.from_file.gains +
                    " state no validated latency range (gains.validated.latency_s), its command latency is " +
                    seconds(latency);
  } else if (const std::string channel =
                 c.params.gains_validated.command_channel.empty() ? "tt" : c.params.gains_validated.command_channel;
             channel != command_channel_name(timing.command_channel)) {
    // A speed twist and a TT point do not move the arm alike (sim/speed_playback.hpp): gains
    // validated through one channel are not through the other.
    gains_problem = "the gains of " + c.params.from_file.gains + " were validated through the " + channel +
                    " command channel (gains.validated.command_channel" +
                    (c.params.gains_validated.command_channel.empty() ? ": not stated, so tt" : "") +
                    "), the robot is commanded through " + command_channel_name(timing.command_channel) +
                    " (robot.command_channel); tune a set for it: `hrcscan tune --channel " +
                    command_channel_name(timing.command_channel) + " ... --out gains.yaml`";
  } else if (!c.params.gains_validated.latency_s->contains(latency)) {
    gains_problem =
        "the gains of " + c.params.from_file.gains + " were validated for a command latency of " +
        range_text(*c.params.gains_validated.latency_s, " s") + ", its command latency is " + seconds(latency) +
        " (the lookahead " + seconds(timing.lookahead_s) + " + half the jitter " + seconds(timing.jitter_s) +
        "); extend the range by tuning a set at this latency: `hrcscan tune "
        "--scenarios <phantoms> --latency-points <the file's points>,<" +
        seconds(latency) + ">" + " ... --out gains.yaml` (the command in the gains file's header, this latency added)";
  }
  if (!gains_problem.empty()) {
    if (choices.allow_unvalidated_gains) {
      notes.push_back("unvalidated gains (--allow-unvalidated-gains): " + gains_problem);
    } else {
      problems.push_back(gains_problem + "; or pass --allow-unvalidated-gains");
    }
  }

  if (!problems.empty()) {
    std::string text = "refused to run on the robot: ";
    for (std::size_t i = 0; i < problems.size(); ++i) text += (i ? "; " : "") + problems[i];
    throw InputError(deploy_file, text);
  }
  return notes;
}

std::string gains_in_use(const DeployConfig& c) {
  const ForceGains& g = c.params.gains;
  const double latency = c.controller.command_latency_s;
  const ForceGains set = latency_set(g, latency);
  const ForceGains run = gains_for_latency(g, latency, c.controller.period_s);
  char scaled[64] = "";
  if (set.reference_latency_s > 0.0)
    std::snprintf(scaled, sizeof scaled, " (its %s set scaled by %.3g)", seconds(set.reference_latency_s).c_str(),
                  latency_scale(set, latency, c.controller.period_s));
  char text[400];
  std::string which = "gains";
  if (g.by_latency_count > 0)
    which = "the set for " + seconds(set.reference_latency_s) + " of the " + std::to_string(g.by_latency_count + 1) +
            " in the latency schedule";
  std::snprintf(
      text, sizeof text, "%s of %s at a command latency of %s: kp %.4g, ki %.4g, kd %.4g, b %.4g N·s/m%s%s",
      which.c_str(), c.params.from_file.gains.empty() ? "the defaults" : c.params.from_file.gains.c_str(),
      seconds(latency).c_str(), run.kp, run.ki, run.kd, run.damping_ns_per_m, scaled,
      run.reference_stiffness_n_per_m > 0.0 ? ", b then scheduled on the stiffness measured at the touch" : "");
  return text;
}

std::string approach_in_use(const DeployConfig& c) {
  const ForceControlConfig& f = c.controller.force;
  if (!(f.max_approach_speed_m_s > 0.0)) return "";
  const double v = f.approach_speed_m_s(c.period_s);
  char text[320];
  if (v < f.max_approach_speed_m_s)
    std::snprintf(text, sizeof text,
                  "guarded approach at %.3g mm/s (force.max_approach_speed_m_s %.3g mm/s, slowed so that a touch on "
                  "%.0f N/m stays within %.3g N with the brake's %.3g ms of coast: force.touch_stiffness_n_per_m, "
                  "touch_peak_n)",
                  v * 1e3, f.max_approach_speed_m_s * 1e3, f.touch_stiffness_n_per_m, f.touch_peak_n,
                  f.brake_coast_s * 1e3);
  else
    std::snprintf(text, sizeof text, "guarded approach at %.3g mm/s (the brake's coast %.3g ms)", v * 1e3,
                  f.brake_coast_s * 1e3);
  return text;
}

std::string stability_margin_in_use(const DeployConfig& c, const RobotTiming& timing) {
  // Printed, not enforced: the linearised model is conservative against the simulator on the
  // damped phantoms at their nominal stiffness (core/control/force_loop_margin.hpp).
  const double latency = c.controller.command_latency_s;
  if (c.params.from_file.gains.empty() || !c.params.gains_validated.stiffness_n_per_m ||
      !(c.params.gains_validated.stiffness_n_per_m->min > 0.0) ||
      c.controller.target_base != TargetBase::kPreviousTarget || !(latency > 0.0))
    return "";
  const double dampings[] = {0.0};
  return "stability (undamped contact): " +
         force_loop_margin_text(c.params.gains, c.controller, latency, timing.ft_period_s,
                                *c.params.gains_validated.stiffness_n_per_m, dampings) +
         "; below 1 the loop is expected to ring there: tune a set for this latency, `hrcscan tune --scenarios "
         "<phantoms> --latency-points <the file's points>," +
         number(latency) + " --stiff 300,0,3000 ... --out gains.yaml`";
}

}  // namespace hrcscan::deploy
