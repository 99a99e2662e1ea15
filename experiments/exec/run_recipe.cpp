#include "experiments/exec/run_recipe.hpp"

#include <stdexcept>

#include "core/io/input_error.hpp"
#include "sim/physics_engine.hpp"

namespace hrcscan::experiments {
namespace {

// A new field here must travel in the recipe, or a cluster task runs other gains or
// another timing than the job asked for: add it below, then bump these.
static_assert(sizeof(GainSet) == 6 * sizeof(double), "GainSet changed: carry the new field in run_recipe");
static_assert(sizeof(ForceGains) == (ForceGains::kMaxLatencySets + 1) * sizeof(GainSet) + sizeof(double),
              "ForceGains changed: carry the new field in run_recipe");
// 6 doubles, 2 bools and an int, padded to 8 doubles.
static_assert(sizeof(RobotTiming) == 13 * sizeof(double), "RobotTiming changed: carry the new field in run_recipe");

nlohmann::json gain_set_json(const GainSet& g) {
  return {{"kp", g.kp},
          {"ki", g.ki},
          {"kd", g.kd},
          {"damping_ns_per_m", g.damping_ns_per_m},
          {"reference_stiffness_n_per_m", g.reference_stiffness_n_per_m},
          {"reference_latency_s", g.reference_latency_s}};
}

nlohmann::json gains_json(const ForceGains& g) {
  nlohmann::json j = gain_set_json(g);
  j["by_latency"] = nlohmann::json::array();
  for (int i = 0; i < g.by_latency_count; ++i)
    j["by_latency"].push_back(gain_set_json(g.by_latency[static_cast<std::size_t>(i)]));
  return j;
}

double number(const nlohmann::json& j, const char* key) {
  if (!j.contains(key) || !j[key].is_number())
    throw InputError(std::string("run recipe: key ") + key, "expected a number");
  return j[key].get<double>();
}

GainSet gain_set_from_json(const nlohmann::json& g) {
  GainSet s;
  s.kp = number(g, "kp");
  s.ki = number(g, "ki");
  s.kd = number(g, "kd");
  s.damping_ns_per_m = number(g, "damping_ns_per_m");
  s.reference_stiffness_n_per_m = number(g, "reference_stiffness_n_per_m");
  s.reference_latency_s = number(g, "reference_latency_s");
  return s;
}

}  // namespace

nlohmann::json run_recipe(const RunJob& job) {
  const Scenario& s = job.scenario;
  if (s.source.empty()) throw std::invalid_argument("run recipe: scenario '" + s.name + "' has no file to load again");
  const RobotTiming& t = s.world.timing;
  nlohmann::json j = {
      {"scenario", std::filesystem::absolute(s.source).string()},
      {"name", s.name},
      {"seed", s.world.seed},
      {"timing",
       {{"lookahead_s", t.lookahead_s},
        {"monitor_period_s", t.monitor_period_s},
        {"monitor_age_s", t.monitor_age_s},
        {"ft_period_s", t.ft_period_s},
        {"jitter_s", t.jitter_s},
        {"tt_clear_ends", t.tt_clear_ends},
        {"tt_reinit_s", t.tt_reinit_s},
        {"tt_state_after_init", t.tt_state_after_init},
        {"tt_underflow_ends", t.tt_underflow_ends},
        {"command_channel", command_channel_name(t.command_channel)},
        {"speed_delay_s", t.speed_delay_s},
        {"speed_acc_m_s2", t.speed_acc_m_s2},
        {"speed_arot_rad_s2", t.speed_arot_rad_s2},
        {"speed_t_s", t.speed_t_s}}},
      {"stiffness_scale", s.world.stiffness_scale},
      {"stiffness_override_n_per_m", s.world.stiffness_override_n_per_m},
      {"contact_damping_ns_per_m", s.world.phantom.damping_ns_per_m},
      {"start_height_m", s.world.start_height_m},
      {"stroke_start_s", s.world.stroke_start_s},
      {"duration_s", s.duration_s},
      {"engine", sim::engine_name(s.world.engine)},
  };
  if (job.override_gains) j["gains"] = gains_json(job.gains);
  return j;
}

RunJob job_from_recipe(const nlohmann::json& j) {
  if (!j.is_object() || !j.contains("scenario") || !j["scenario"].is_string())
    throw InputError("run recipe: key scenario", "expected the scenario file");
  RunJob job;
  job.scenario = load_scenario(j["scenario"].get<std::string>());
  Scenario& s = job.scenario;
  if (j.contains("name") && j["name"] != s.name)
    throw InputError("run recipe: key name",
                     "the scenario file is now named '" + s.name + "', not " + j["name"].dump());
  if (!j.contains("seed") || !j["seed"].is_number_unsigned())
    throw InputError("run recipe: key seed", "expected a seed");
  s.world.seed = j["seed"].get<std::uint64_t>();
  if (!j.contains("timing") || !j["timing"].is_object())
    throw InputError("run recipe: key timing", "expected a mapping");
  const auto& t = j["timing"];
  s.world.timing.lookahead_s = number(t, "lookahead_s");
  s.world.timing.monitor_period_s = number(t, "monitor_period_s");
  s.world.timing.monitor_age_s = number(t, "monitor_age_s");
  s.world.timing.ft_period_s = number(t, "ft_period_s");
  s.world.timing.jitter_s = number(t, "jitter_s");
  if (!t.contains("tt_clear_ends") || !t["tt_clear_ends"].is_boolean() || !t.contains("tt_underflow_ends") ||
      !t["tt_underflow_ends"].is_boolean())
    throw InputError("run recipe: key timing.tt_clear_ends / tt_underflow_ends", "expected true or false");
  s.world.timing.tt_clear_ends = t["tt_clear_ends"].get<bool>();
  s.world.timing.tt_reinit_s = number(t, "tt_reinit_s");
  s.world.timing.tt_state_after_init = static_cast<int>(number(t, "tt_state_after_init"));
  s.world.timing.tt_underflow_ends = t["tt_underflow_ends"].get<bool>();
  // The speed channel's keys (absent in recipes written before it: the TT channel).
  if (t.contains("command_channel")) {
    const auto& c = t["command_channel"];
    if (!c.is_string() || (c.get<std::string>() != "tt" && c.get<std::string>() != "speed"))
      throw InputError("run recipe: key timing.command_channel", "expected \"tt\" or \"speed\"");
    s.world.timing.command_channel = c.get<std::string>() == "speed" ? CommandChannel::kSpeed : CommandChannel::kTt;
    s.world.timing.speed_delay_s = number(t, "speed_delay_s");
    s.world.timing.speed_acc_m_s2 = number(t, "speed_acc_m_s2");
    s.world.timing.speed_arot_rad_s2 = number(t, "speed_arot_rad_s2");
    s.world.timing.speed_t_s = number(t, "speed_t_s");
  }
  s.world.stiffness_scale = number(j, "stiffness_scale");
  s.world.stiffness_override_n_per_m = number(j, "stiffness_override_n_per_m");
  // Absent in recipes written before the damping condition: the phantom's own.
  if (j.contains("contact_damping_ns_per_m")) s.world.phantom.damping_ns_per_m = number(j, "contact_damping_ns_per_m");
  s.world.start_height_m = number(j, "start_height_m");
  s.world.stroke_start_s = number(j, "stroke_start_s");
  s.duration_s = number(j, "duration_s");
  // Absent in recipes written before the MuJoCo engine: Bullet, as they ran.
  if (j.contains("engine")) {
    if (!j["engine"].is_string()) throw InputError("run recipe: key engine", "expected bullet or mujoco");
    s.world.engine = sim::parse_engine_kind(j["engine"].get<std::string>(), "run recipe: key engine");
  }
  if (j.contains("gains")) {
    const auto& g = j["gains"];
    job.override_gains = true;
    static_cast<GainSet&>(job.gains) = gain_set_from_json(g);
    if (!g.contains("by_latency") || !g["by_latency"].is_array() ||
        g["by_latency"].size() > static_cast<std::size_t>(ForceGains::kMaxLatencySets))
      throw InputError("run recipe: key gains.by_latency",
                       "expected a list of at most " + std::to_string(ForceGains::kMaxLatencySets) + " gain sets");
    for (const auto& set : g["by_latency"])
      job.gains.by_latency[static_cast<std::size_t>(job.gains.by_latency_count++)] = gain_set_from_json(set);
  }
  return job;
}

}  // namespace hrcscan::experiments
