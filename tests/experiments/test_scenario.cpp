// Scenario files: the shipped ones load, a malformed one names the key.

#include <gtest/gtest.h>

#include <string>

#include "core/io/input_error.hpp"
#include "experiments/run/scenario.hpp"

namespace hrcscan::experiments {
namespace {

const std::string kData = HRCSCAN_DATA_DIR;

const char* kValid = R"(
name: t
phantom: chest
operator: volunteer_c
mode: teleoperation
duration_s: 45
seed: 7
start: {height_m: 0.01, x_m: 0.44}
controller: {ft_filter: {cutoff_hz: 3.5}, safety: {max_force_n: 25}}
params: {gains: {kp: 0.2, ki: 2.0, kd: 0.0, damping_ns_per_m: 60}}
stiffness_n_per_m: 3000
)";

std::string error_of(const std::string& text) {
  try {
    parse_scenario(text, "bad.yaml", kData + "/scenarios");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}

TEST(Scenario, ShippedScenariosLoad) {
  for (const char* name : {"belly_hrc", "chest_hrc", "belly_teleop_only", "chest_teleop_only"}) {
    const Scenario s = load_scenario(kData + "/scenarios/" + name + ".yaml");
    EXPECT_EQ(s.name, name);
    EXPECT_GE(s.duration_s, kMinScenarioDuration);
    const bool hrc = std::string(name).find("hrc") != std::string::npos;
    EXPECT_EQ(s.world.mode, hrc ? sim::ScanMode::kHybrid : sim::ScanMode::kTeleoperation);
    EXPECT_EQ(s.controller.mode, hrc ? ControlMode::kHybrid : ControlMode::kTeleoperation);
    EXPECT_TRUE(s.load_from_truth);
    EXPECT_DOUBLE_EQ(s.params.gains.kd, 0.3);  // the paper's gains
    EXPECT_GT(s.world.start_height_m, 0.0);
  }
}

TEST(Scenario, InlineOverridesAndValues) {
  const Scenario s = parse_scenario(kValid, "t.yaml", kData + "/scenarios");
  EXPECT_EQ(s.phantom, "chest");
  EXPECT_EQ(s.world.phantom.name, "chest");
  EXPECT_EQ(s.world.operator_profile.name, "volunteer_c");
  EXPECT_EQ(s.world.seed, 7u);
  EXPECT_DOUBLE_EQ(s.duration_s, 45.0);
  EXPECT_DOUBLE_EQ(s.world.start_height_m, 0.01);
  EXPECT_DOUBLE_EQ(s.world.start_x_m, 0.44);
  EXPECT_TRUE(std::isnan(s.world.start_y_m));
  EXPECT_DOUBLE_EQ(s.controller.ft_filter.cutoff_hz, 3.5);
  EXPECT_DOUBLE_EQ(s.controller.safety.max_force_n, 25.0);
  // Keys not overridden keep the shipped controller.yaml's values.
  EXPECT_DOUBLE_EQ(s.controller.force.desired_force_n, -5.0);
  EXPECT_DOUBLE_EQ(s.params.gains.ki, 2.0);
  EXPECT_DOUBLE_EQ(s.world.stiffness_override_n_per_m, 3000.0);
  EXPECT_EQ(s.world.mode, sim::ScanMode::kTeleoperation);
}

TEST(Scenario, MalformedScenarioNamesTheKey) {
  const std::string v = kValid;
  EXPECT_NE(error_of(replace(v, "duration_s: 45", "duration_s: 10")).find("duration_s"), std::string::npos);
  EXPECT_NE(error_of(replace(v, "duration_s: 45", "duration_s: long")).find("duration_s"), std::string::npos);
  EXPECT_NE(error_of(replace(v, "phantom: chest", "phantom: liver")).find("phantom"), std::string::npos);
  EXPECT_NE(error_of(replace(v, "operator: volunteer_c", "operator: volunteer_z")).find("operator"), std::string::npos);
  EXPECT_NE(error_of(replace(v, "mode: teleoperation", "mode: auto")).find("mode"), std::string::npos);
  EXPECT_NE(error_of(replace(v, "seed: 7", "seed: -1")).find("seed"), std::string::npos);
  EXPECT_NE(error_of(replace(v, "start: {height_m: 0.01, x_m: 0.44}", "start: {x_m: 0.44}")).find("start.height_m"),
            std::string::npos);
  EXPECT_NE(error_of(replace(v, "height_m: 0.01", "height_m: 0.01, z_m: 3")).find("z_m"), std::string::npos);
  EXPECT_NE(error_of(replace(v, "cutoff_hz: 3.5", "cutoff_hz: abc")).find("controller.ft_filter.cutoff_hz"),
            std::string::npos);
  EXPECT_NE(error_of(replace(v, "kp: 0.2", "kp: x")).find("kp"), std::string::npos);
  EXPECT_NE(error_of(v + "colour: red\n").find("colour"), std::string::npos);
  EXPECT_NE(error_of(replace(v, "phantom: chest\n", "")).find("phantom"), std::string::npos);
  EXPECT_NE(error_of("controller: nowhere.yaml\n" +
                     replace(v, "controller: {ft_filter: {cutoff_hz: 3.5}, safety: {max_force_n: 25}}\n", ""))
                .find("controller"),
            std::string::npos);
  EXPECT_NE(error_of("a: [1, 2").find("bad.yaml"), std::string::npos);
}

TEST(Scenario, MissingFileIsAnInputError) { EXPECT_THROW(load_scenario("/nonexistent/scenario.yaml"), InputError); }

}  // namespace
}  // namespace hrcscan::experiments
