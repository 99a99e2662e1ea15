#include "experiments/run/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/config/controller_config_file.hpp"
#include "core/config/parameters_file.hpp"
#include "core/config/robot_timing_file.hpp"
#include "core/config/yaml_reader.hpp"
#include "core/io/input_error.hpp"
#include "sim/operator_profile.hpp"
#include "sim/phantom_file.hpp"

namespace hrcscan::experiments {
namespace {

bool looks_like_path(const std::string& s) {
  return s.find('/') != std::string::npos || s.ends_with(".yaml") || s.ends_with(".yml");
}

std::filesystem::path resolve(const std::filesystem::path& base_dir, const std::string& p) {
  const std::filesystem::path path(p);
  return path.is_absolute() || base_dir.empty() ? path : base_dir / path;
}

YAML::Node load_yaml_file(const std::filesystem::path& path) { return YamlReader::load(path).node(); }

ControllerConfig read_controller(const YamlReader& doc, const std::filesystem::path& base_dir) {
  const std::filesystem::path default_file = sim::shipped_data_dir() / "config" / "controller.yaml";
  if (!doc.has("controller")) return load_controller_config(default_file);
  const YAML::Node node = doc.node()["controller"];
  if (node.IsScalar()) {
    const auto path = resolve(base_dir, node.Scalar());
    if (!std::filesystem::exists(path)) doc.fail("controller", "file '" + path.string() + "' does not exist");
    return load_controller_config(path);
  }
  if (!node.IsMap()) doc.fail("controller", "expected a path or a mapping of controller.yaml keys");
  YAML::Node inline_keys = YAML::Clone(node);
  std::filesystem::path file = default_file;
  if (node["file"]) {
    if (!node["file"].IsScalar()) doc.fail("controller.file", "expected a path");
    file = resolve(base_dir, node["file"].Scalar());
    if (!std::filesystem::exists(file)) doc.fail("controller.file", "file '" + file.string() + "' does not exist");
    inline_keys.remove("file");
  }
  const YAML::Node merged = yaml_overlay(load_yaml_file(file), inline_keys);
  // Errors name the scenario file and the key under `controller`.
  return read_controller_config(YamlReader(merged, doc.file(), "controller"));
}

Parameters read_params(const YamlReader& doc, const std::filesystem::path& base_dir) {
  const std::filesystem::path default_file = sim::shipped_data_dir() / "params" / "paper.yaml";
  if (!doc.has("params")) return load_parameters(default_file);
  const YAML::Node node = doc.node()["params"];
  if (node.IsScalar()) {
    const auto path = resolve(base_dir, node.Scalar());
    if (!std::filesystem::exists(path)) doc.fail("params", "file '" + path.string() + "' does not exist");
    return load_parameters(path);
  }
  if (!node.IsMap()) doc.fail("params", "expected a path or a mapping (gains, friction, load)");
  YAML::Emitter emitter;
  emitter << node;
  return parse_parameters(emitter.c_str(), doc.file() + ": key params");
}

/// `timing:` — a mapping of RobotTiming keys, optionally over a `deploy:` file's
/// timing (what is tuned is what is deployed) or a timing `file:` (written by
/// `hrcscan identify-latency`); or a path to either kind of file.
RobotTiming read_timing(const YamlReader& doc, const std::filesystem::path& base_dir) {
  if (!doc.has("timing")) return RobotTiming{};
  const YAML::Node node = doc.node()["timing"];
  auto from_file = [&](const std::string& key, const std::string& p) {
    const auto path = resolve(base_dir, p);
    if (!std::filesystem::exists(path)) doc.fail(key, "file '" + path.string() + "' does not exist");
    const YamlReader f = YamlReader::load(path);
    if (f.has("timing") && !f.has("robot")) return load_robot_timing(path);
    if (f.has("robot")) return load_deploy_timing(path);
    doc.fail(key, "'" + path.string() + "' is neither a timing file (timing:) nor a deploy file (robot:)");
  };
  if (node.IsScalar()) return from_file("timing", node.Scalar());
  if (!node.IsMap()) doc.fail("timing", "expected a mapping of timing keys or a path to a timing or deploy file");
  RobotTiming base;
  YAML::Node keys = YAML::Clone(node);
  for (const char* k : {"deploy", "file"}) {
    if (!node[k]) continue;
    if (!node[k].IsScalar()) doc.fail(std::string("timing.") + k, "expected a path");
    base = from_file(std::string("timing.") + k, node[k].Scalar());
    keys.remove(k);
  }
  return read_robot_timing(YamlReader(keys, doc.file(), "timing"), base);
}

}  // namespace

const char* scan_mode_name(sim::ScanMode mode) { return mode == sim::ScanMode::kHybrid ? "hybrid" : "teleoperation"; }

Scenario parse_scenario(const std::string& text, const std::string& name, const std::filesystem::path& base_dir) {
  const YamlReader doc = YamlReader::parse(text, name);
  if (doc.node().IsNull())
    throw InputError(name, "empty scenario (expected phantom, operator, mode, duration_s, seed, start)");
  doc.reject_unknown({"name", "phantom", "operator", "mode", "duration_s", "seed", "start", "controller", "params",
                      "load", "stiffness_scale", "stiffness_n_per_m", "stroke_start_s", "timing"});
  Scenario s;
  s.name = doc.string_or("name", std::filesystem::path(name).stem().string());

  s.phantom = doc.string("phantom");
  s.operator_name = doc.string("operator");
  const std::string mode = doc.choice_or("mode", "hybrid", {"hybrid", "teleoperation"});
  s.world.mode = mode == "hybrid" ? sim::ScanMode::kHybrid : sim::ScanMode::kTeleoperation;
  s.duration_s = doc.number("duration_s", kMinScenarioDuration, 3600.0);
  s.world.seed = static_cast<std::uint64_t>(doc.integer("seed", 0, 2147483647L));

  try {
    s.world.phantom = looks_like_path(s.phantom) ? sim::load_phantom_spec(resolve(base_dir, s.phantom))
                                                 : sim::load_shipped_phantom(s.phantom);
  } catch (const InputError& e) {
    doc.fail("phantom", e.what());
  }
  try {
    s.world.operator_profile = looks_like_path(s.operator_name)
                                   ? sim::load_operator_profile(resolve(base_dir, s.operator_name))
                                   : sim::load_shipped_operator(s.operator_name);
  } catch (const InputError& e) {
    doc.fail("operator", e.what());
  }

  const YamlReader start = doc.child("start");
  start.reject_unknown({"height_m", "x_m", "y_m"});
  s.world.start_height_m = start.number("height_m", 0.0, 0.3);
  if (start.has("x_m")) s.world.start_x_m = start.number("x_m", -1.5, 1.5);
  if (start.has("y_m")) s.world.start_y_m = start.number("y_m", -1.5, 1.5);

  s.world.stiffness_scale = doc.number_or("stiffness_scale", 1.0, 0.01, 100.0);
  s.world.stiffness_override_n_per_m = doc.number_or("stiffness_n_per_m", 0.0, 0.0, 1e6);
  s.world.stroke_start_s = doc.number_or("stroke_start_s", s.world.stroke_start_s, 0.0, 3600.0);

  s.controller = read_controller(doc, base_dir);
  s.controller.mode = s.world.mode == sim::ScanMode::kHybrid ? ControlMode::kHybrid : ControlMode::kTeleoperation;
  s.world.control_period_s = s.controller.period_s;
  s.world.teleoperation = s.controller.teleoperation;
  {
    const double ratio = s.world.control_period_s / s.world.physics_dt_s;
    if (std::abs(ratio - std::round(ratio)) > 1e-9)
      doc.fail("controller.period_s", "must be a whole multiple of the 1 ms physics step");
  }

  s.world.timing = read_timing(doc, base_dir);
  s.params = read_params(doc, base_dir);
  s.load_from_truth = doc.choice_or("load", "truth", {"truth", "params"}) == "truth";
  return s;
}

Scenario load_scenario(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), "cannot open scenario file");
  std::ostringstream text;
  text << in.rdbuf();
  Scenario s = parse_scenario(text.str(), path.string(), path.parent_path());
  s.source = path;
  return s;
}

}  // namespace hrcscan::experiments
