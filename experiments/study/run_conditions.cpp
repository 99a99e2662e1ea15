#include "experiments/study/run_conditions.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

#include "core/io/input_error.hpp"
#include "core/robot/robot_timing.hpp"

namespace hrcscan::experiments {

std::vector<ConditionedScenario> expand_conditions(const std::vector<Scenario>& scenarios, const RunConditions& c) {
  const bool speed = c.channel == CommandChannel::kSpeed;
  for (const double l : c.lookahead_s)
    if (speed ? !(l >= 0.0 && l <= 1.0) : !(l >= kMinLookaheadS && l <= kMaxLookaheadS))
      throw InputError(
          speed ? "speed delay" : "lookahead",
          std::string("expected values in ") + (speed ? "[0, 1]" : "[0.01, 1]") + " s, got " + std::to_string(l));
  for (const double d : c.contact_damping_ns_per_m)
    if (!(std::isnan(d) || (d >= 0.0 && d < 1e6)))
      throw InputError("contact damping", "expected values >= 0 N·s/m or own, got " + std::to_string(d));
  for (const double k : c.stiffness_n_per_m)
    if (!(k >= 0.0 && k < 1e7)) throw InputError("stiffness", "expected values >= 0 N/m, got " + std::to_string(k));
  for (const double h : c.start_height_m)
    if (!(h >= 0.0 && h <= 0.3))
      throw InputError("start height", "expected values in [0, 0.3] m, got " + std::to_string(h));
  const std::vector<double> none = {std::nan("")};
  const auto& ks = c.stiffness_n_per_m.empty() ? none : c.stiffness_n_per_m;
  const auto& ds = c.contact_damping_ns_per_m.empty() ? none : c.contact_damping_ns_per_m;
  const bool damping_varies = !c.contact_damping_ns_per_m.empty();
  const auto& hs = c.start_height_m.empty() ? none : c.start_height_m;
  const auto& ls = c.lookahead_s.empty() ? none : c.lookahead_s;
  std::vector<ConditionedScenario> out;
  for (const Scenario& base : scenarios)
    for (const double k : ks)
      for (const double d : ds)
        for (const double h : hs)
          for (const double l : ls) {
            ConditionedScenario v{base, base.name, 0.0, 0.0};
            Scenario& s = v.scenario;
            if (c.channel) s.world.timing.command_channel = *c.channel;
            v.lookahead_s = s.world.timing.channel_latency_s();
            if (!std::isnan(k) && k > 0.0) {
              s.world.stiffness_override_n_per_m = k;
              s.world.stiffness_scale = 1.0;
            }
            v.stiffness_n_per_m = (s.world.stiffness_override_n_per_m > 0.0 ? s.world.stiffness_override_n_per_m
                                                                            : s.world.phantom.stiffness_n_per_m) *
                                  s.world.stiffness_scale;
            if (!std::isnan(k) && k > 0.0) v.label += " " + std::to_string(std::lround(k)) + " N/m";
            if (!std::isnan(d)) s.world.phantom.damping_ns_per_m = d;
            v.contact_damping_ns_per_m = s.world.phantom.damping_ns_per_m;
            if (damping_varies) v.label += " c " + std::to_string(std::lround(v.contact_damping_ns_per_m)) + " N·s/m";
            if (!std::isnan(h)) {
              s.world.start_height_m = h;
              char b[32];
              std::snprintf(b, sizeof b, " h %.3g m", h);
              v.label += b;
            }
            if (!std::isnan(l)) set_command_latency(v, l);
            if (c.duration_after_contact_s > 0.0) {
              // At the approach's speed on the robot it runs on (the touch's bound takes the
              // brake's coast: ForceControlConfig::approach_speed_m_s).
              ControllerConfig timed = s.controller;
              apply_robot_timing(timed, s.world.timing, timed.period_s);
              const double v_app = timed.force.approach_speed_m_s(timed.period_s);
              const double approach = v_app > 0.0 ? s.world.start_height_m / v_app : 0.0;
              s.duration_s = c.duration_after_contact_s + approach;
            }
            out.push_back(std::move(v));
          }
  return out;
}

void set_command_latency(ConditionedScenario& v, double latency_s) {
  RobotTiming& t = v.scenario.world.timing;
  t.channel_latency_s() = latency_s;
  v.lookahead_s = latency_s;
}

double equivalent_latency(CommandChannel channel, double latency_s, double period_s) {
  return channel == CommandChannel::kSpeed ? latency_s + period_s : latency_s;
}

std::vector<double> parse_damping_list(const std::string& text, const std::string& what) {
  // `own` reads as a placeholder number, then becomes NaN: the number parser's checks stay one.
  std::string numbers;
  std::vector<bool> own;
  for (std::size_t begin = 0; begin <= text.size();) {
    const std::size_t end = std::min(text.find(',', begin), text.size());
    const std::string item = text.substr(begin, end - begin);
    own.push_back(item == "own");
    numbers += (begin ? "," : "") + (own.back() ? std::string("0") : item);
    begin = end + 1;
  }
  std::vector<double> out = parse_number_list(numbers, what);
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (!(out[i] >= 0.0)) throw InputError(what, "expected values >= 0 N·s/m or own, got '" + text + "'");
    if (own[i]) out[i] = std::nan("");
  }
  return out;
}

std::vector<double> parse_number_list(const std::string& text, const std::string& what) {
  std::vector<double> out;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t end = std::min(text.find(',', begin), text.size());
    const std::string item = text.substr(begin, end - begin);
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
    if (item.empty() || ec != std::errc() || ptr != item.data() + item.size() || !std::isfinite(v))
      throw InputError(what, "expected comma-separated numbers, got '" + text + "'");
    out.push_back(v);
    begin = end + 1;
  }
  return out;
}

}  // namespace hrcscan::experiments
