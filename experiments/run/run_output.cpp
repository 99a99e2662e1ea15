#include "experiments/run/run_output.hpp"

#include <nlohmann/json.hpp>

#include "core/config/parameters_file.hpp"
#include "core/io/atomic_file.hpp"
#include "core/robot/robot_timing.hpp"
#include "experiments/report/plot_script.hpp"
#include "sim/physics_engine.hpp"

namespace hrcscan::experiments {

std::string summary_document(const Scenario& scenario, const RunOutcome& outcome) {
  nlohmann::ordered_json doc = summary_json(outcome.summary);
  nlohmann::ordered_json sc;
  sc["name"] = scenario.name;
  sc["phantom"] = scenario.phantom;
  sc["operator"] = scenario.operator_name;
  sc["mode"] = scan_mode_name(scenario.world.mode);
  sc["engine"] = sim::engine_name(scenario.world.engine);
  sc["command_channel"] = command_channel_name(scenario.world.timing.command_channel);
  sc["command_latency_s"] = scenario.world.timing.command_latency_s();  // the channel's, with half the jitter
  sc["seed"] = scenario.world.seed;
  sc["duration_s"] = scenario.duration_s;
  sc["start_height_m"] = scenario.world.start_height_m;
  sc["stiffness_scale"] = scenario.world.stiffness_scale;
  sc["stiffness_n_per_m"] = scenario.world.stiffness_override_n_per_m;
  sc["desired_force_n"] = scenario.controller.force.desired_force_n;
  sc["max_force_n"] = scenario.controller.safety.max_force_n;
  const ForceGains& g = outcome.params.gains;
  sc["gains"] = {{"kp", g.kp}, {"ki", g.ki}, {"kd", g.kd}, {"damping_ns_per_m", g.damping_ns_per_m}};
  doc["scenario"] = sc;
  doc["session_stop"] = outcome.session.reason.empty() ? "ok" : outcome.session.reason;
  return doc.dump(2) + "\n";
}

RunFiles run_to_directory(const Scenario& scenario, const std::filesystem::path& dir, bool plot,
                          RunOutcome* outcome_out, const ForceGains* gains, TickTap* tap) {
  std::filesystem::create_directories(dir);
  RunFiles files;
  files.log = dir / "log.csv";
  files.summary = dir / "summary.json";
  files.plot = dir / "force.png";
  RunOutcome outcome;
  {
    AtomicFile log(files.log);
    outcome = run_scenario(scenario, &log.stream(), gains, tap);
    log.commit();
  }
  write_file_atomically(files.summary, summary_document(scenario, outcome));
  if (plot)
    files.plotted = run_plot_script("plot_run.py", {files.log.string(), files.summary.string(), files.plot.string()},
                                    files.plot_error);
  if (outcome_out) *outcome_out = std::move(outcome);
  return files;
}

}  // namespace hrcscan::experiments
