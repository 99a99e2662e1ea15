#include "experiments/study/run_conditions.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

#include "core/io/input_error.hpp"
#include "core/robot/robot_timing.hpp"

namespace hrcscan::experiments {

std::vector<ConditionedScenario> expand_conditions(const std::vector<Scenario>& scenarios, const RunConditions& c) {
  for (const double l : c.lookahead_s)
    if (!(l >= kMinLookaheadS && l <= kMaxLookaheadS))
      throw InputError("lookahead", "expected values in [0.01, 1] s, got " + std::to_string(l));
  for (const double k : c.stiffness_n_per_m)
    if (!(k >= 0.0 && k < 1e7)) throw InputError("stiffness", "expected values >= 0 N/m, got " + std::to_string(k));
  for (const double h : c.start_height_m)
    if (!(h >= 0.0 && h <= 0.3))
      throw InputError("start height", "expected values in [0, 0.3] m, got " + std::to_string(h));
  const std::vector<double> none = {std::nan("")};
  const auto& ks = c.stiffness_n_per_m.empty() ? none : c.stiffness_n_per_m;
  const auto& hs = c.start_height_m.empty() ? none : c.start_height_m;
  const auto& ls = c.lookahead_s.empty() ? none : c.lookahead_s;
  std::vector<ConditionedScenario> out;
  for (const Scenario& base : scenarios)
    for (const double k : ks)
      for (const double h : hs)
        for (const double l : ls) {
          ConditionedScenario v{base, base.name, base.world.timing.lookahead_s, 0.0};
          Scenario& s = v.scenario;
          if (!std::isnan(k) && k > 0.0) {
            s.world.stiffness_override_n_per_m = k;
            s.world.stiffness_scale = 1.0;
          }
          v.stiffness_n_per_m = (s.world.stiffness_override_n_per_m > 0.0 ? s.world.stiffness_override_n_per_m
                                                                          : s.world.phantom.stiffness_n_per_m) *
                                s.world.stiffness_scale;
          if (!std::isnan(k) && k > 0.0) v.label += " " + std::to_string(std::lround(k)) + " N/m";
          if (!std::isnan(h)) {
            s.world.start_height_m = h;
            char b[32];
            std::snprintf(b, sizeof b, " h %.3g m", h);
            v.label += b;
          }
          if (!std::isnan(l)) {
            s.world.timing.lookahead_s = l;
            v.lookahead_s = l;
          }
          if (c.duration_after_contact_s > 0.0) {
            const double v_app = s.controller.force.max_approach_speed_m_s;
            const double approach = v_app > 0.0 ? s.world.start_height_m / v_app : 0.0;
            s.duration_s = c.duration_after_contact_s + approach;
          }
          out.push_back(std::move(v));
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
