// Configuration and parameter files: the defaults are the paper's, every key is
// validated, and errors name the file and the key.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "core/config/controller_config_file.hpp"
#include "core/config/parameters_file.hpp"

#include <nlohmann/json.hpp>
#include "core/io/input_error.hpp"

namespace hrcscan {
namespace {

std::string error_of(const std::string& yaml) {
  try {
    parse_controller_config(yaml, "c.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ControllerConfigFile, ShippedDefaultIsThePapersSection6) {
  const ControllerConfig c = load_controller_config(std::string(HRCSCAN_DATA_DIR) + "/config/controller.yaml");
  EXPECT_EQ(c.mode, ControlMode::kHybrid);
  EXPECT_DOUBLE_EQ(c.period_s, 0.02);
  EXPECT_DOUBLE_EQ(c.force.desired_force_n, -5.0);
  EXPECT_EQ(c.teleoperation.scale, Vec3(4, 4, 4));
  EXPECT_EQ(c.teleoperation.R_RE_TB, (Mat3() << 0, 0, -1, 1, 0, 0, 0, -1, 0).finished());
  EXPECT_EQ(c.teleoperation.R_RB_TB, (Mat3() << 0, 0, -1, -1, 0, 0, 0, 1, 0).finished());
  EXPECT_DOUBLE_EQ(c.safety.max_force_n, 20.0);
  EXPECT_NEAR(c.safety.max_tilt_rad, M_PI / 4, 1e-15);
  // The file and the compiled-in defaults agree.
  const ControllerConfig d;
  EXPECT_EQ(c.ft_filter.cutoff_hz, d.ft_filter.cutoff_hz);
  EXPECT_EQ(c.orientation.max_step_rad, d.orientation.max_step_rad);
  EXPECT_EQ(c.xy_admittance.stiffness_n_per_m, d.xy_admittance.stiffness_n_per_m);
}

TEST(ControllerConfigFile, ErrorsNameFileAndKey) {
  EXPECT_NE(error_of("safety: {max_force_n: abc}").find("c.yaml: key safety.max_force_n: expected a finite number"),
            std::string::npos);
  EXPECT_NE(error_of("safety: {max_force_n: -3}").find("safety.max_force_n: expected a number in [0, 10000]"),
            std::string::npos);
  EXPECT_NE(error_of("mode: autonomous").find("key mode: expected one of hybrid, teleoperation"), std::string::npos);
  EXPECT_NE(error_of("force: {desired_forc_n: 3}").find("key force.desired_forc_n: unknown key"), std::string::npos);
  EXPECT_NE(error_of("teleoperation: {R_RE_TB: [[1,0,0],[0,1,0],[0,0,2]]}").find("rotation matrix"), std::string::npos);
  EXPECT_NE(error_of("ft_filter: {window: 2.5}").find("ft_filter.window: expected an integer"), std::string::npos);
  EXPECT_NE(error_of("orientation: {contact_on_n: 1, contact_off_n: 2}").find("contact_off_n"), std::string::npos);
  EXPECT_NE(error_of("orientation: {gain: 1.5}").find("gain"), std::string::npos);
  EXPECT_NE(error_of("inertia_compensation: {delay_ticks: 9}").find("delay_ticks"), std::string::npos);
  EXPECT_NE(error_of("orientation: {filter: {type: kalman}}").find("type"), std::string::npos);
  EXPECT_NE(error_of("force: {compensate_latency_beyond_s: -0.01}").find("force.compensate_latency_beyond_s"),
            std::string::npos);
  EXPECT_EQ(
      parse_controller_config("force: {compensate_latency_beyond_s: 0.04}", "c.yaml").force.compensate_latency_beyond_s,
      0.04);
  EXPECT_NE(error_of("force: {touch_force_limit_n: 4}").find("force.touch_force_limit_n: must exceed contact_on_n"),
            std::string::npos);
  const ControllerConfig touch = parse_controller_config(
      "force: {touch_force_limit_n: 7, reseed_filter_at_touch: true, stiffness_estimation: {touch_tick_from_n: 0.2}}",
      "c.yaml");
  EXPECT_EQ(touch.force.touch_force_limit_n, 7.0);
  EXPECT_TRUE(touch.force.reseed_filter_at_touch);
  EXPECT_EQ(touch.force.stiffness_estimation.touch_tick_from_n, 0.2);
  const ControllerConfig bound = parse_controller_config(
      "force: {touch_force_limit_n: 7, touch_stiffness_n_per_m: 8000, touch_peak_n: 7.5}", "c.yaml");
  EXPECT_EQ(bound.force.touch_stiffness_n_per_m, 8000.0);
  EXPECT_EQ(bound.force.touch_peak_n, 7.5);
  EXPECT_NE(error_of("force: {touch_force_limit_n: 7, touch_stiffness_n_per_m: 8000}")
                .find("force.touch_stiffness_n_per_m: the touch's bound takes both"),
            std::string::npos);
  EXPECT_NE(error_of("force: {touch_stiffness_n_per_m: 8000, touch_peak_n: 7.5}")
                .find("force.touch_stiffness_n_per_m: bounds the early touch"),
            std::string::npos);
  EXPECT_NE(error_of("force: {touch_force_limit_n: 7, touch_stiffness_n_per_m: 8000, touch_peak_n: 6}")
                .find("force.touch_peak_n: must be at least touch_force_limit_n"),
            std::string::npos);
  EXPECT_NE(error_of("safety: [1, 2]").find("key safety: expected a mapping"), std::string::npos);
  EXPECT_NE(error_of("a: [1, 2").find("c.yaml:"), std::string::npos);  // syntax error with a line number
}

TEST(InputErrorText, ControlCharactersOfAQuotedValueAreEscapedSoTheMessageIsOneLine) {
  // A value quoted from a file or a datagram may hold a newline or a terminal escape.
  const InputError e("log.csv:3", "expected a number, got 'a\nb\x1b[2J\t\x7f'");
  EXPECT_STREQ(e.what(), "log.csv:3: expected a number, got 'a\\nb\\x1b[2J\\t\\x7f'");
  EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
  EXPECT_EQ(escape_control_characters("plain: 5 N, \xc2\xb0"), "plain: 5 N, \xc2\xb0");  // UTF-8 passes
  EXPECT_NE(error_of("mode: \"a\\nb\"").find("a\\nb"), std::string::npos);               // a YAML value with a newline
}

TEST(ControllerConfigFile, DegreesAreConverted) {
  const ControllerConfig c = parse_controller_config("orientation: {max_step_deg: 1.0}", "c.yaml");
  EXPECT_NEAR(c.orientation.max_step_rad, M_PI / 180.0, 1e-15);
  EXPECT_EQ(c.orientation.gain, 0.2);      // the default (Eq. 45 literally is 1)
  EXPECT_FALSE(c.orientation.own_filter);  // the paper: the direction of F_e itself
  const ControllerConfig o =
      parse_controller_config("orientation: {gain: 0.2, filter: {type: lowpass, cutoff_hz: 2}}", "c.yaml");
  EXPECT_EQ(o.orientation.gain, 0.2);
  EXPECT_TRUE(o.orientation.own_filter);
  EXPECT_EQ(o.orientation.filter.type, FtFilterType::kLowPass);
  EXPECT_EQ(o.orientation.filter.cutoff_hz, 2.0);
  EXPECT_FALSE(c.inertia.enabled);  // not in the paper: off unless asked for
  const ControllerConfig i = parse_controller_config(
      "inertia_compensation: {enabled: true, delay_ticks: 2, tcp_in_SS_m: [0, 0, 0.1]}", "c.yaml");
  EXPECT_TRUE(i.inertia.enabled);
  EXPECT_EQ(i.inertia.delay_ticks, 2);
  EXPECT_EQ(i.inertia.tcp_in_SS_m, Vec3(0, 0, 0.1));
}

TEST(ParametersFile, RoundTripsAndMerges) {
  Parameters p;
  p.load.gravity_n = 4.9;
  p.load.com_SS = Vec3(0, 0, 0.05);
  p.load.force_bias_SS = Vec3(0.1, -0.2, 0.3);
  p.load.torque_bias_SS = Vec3(0.01, 0, -0.02);
  p.friction.mu_k = 0.55;
  p.gains = ForceGains{0.5, 3.0, 0.0, 40.0};
  const Parameters q = parse_parameters(parameters_yaml(p), "p.yaml");
  EXPECT_EQ(q.load.gravity_n, p.load.gravity_n);
  EXPECT_EQ(q.load.com_SS, p.load.com_SS);
  EXPECT_EQ(q.load.force_bias_SS, p.load.force_bias_SS);
  EXPECT_EQ(q.load.torque_bias_SS, p.load.torque_bias_SS);
  EXPECT_EQ(q.friction.mu_k, 0.55);
  EXPECT_EQ(q.gains.ki, 3.0);
  EXPECT_EQ(q.gains.damping_ns_per_m, 40.0);
  // A file with only a friction section keeps the paper's gains.
  const Parameters f = parse_parameters("friction: {mu_k: 0.4}\n", "f.yaml");
  EXPECT_EQ(f.gains.kp, 0.08);
  EXPECT_EQ(f.friction.mu_k, 0.4);
  EXPECT_EQ(parameters_json(p)["gains"]["ki"], 3.0);
}

TEST(ParametersFile, ErrorsNameTheKey) {
  try {
    parse_parameters("load: {gravity_n: 4.9, com_m: [0, 0]}\n", "p.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("p.yaml: key load.com_m: expected 3 numbers, got 2"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(parse_parameters("gains: {damping_ns_per_m: 0}\n", "p.yaml"), InputError);
}

std::string parameters_error(const std::string& yaml) {
  try {
    parse_parameters(yaml, "p.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ParametersFile, GainsStateWhatTheyWereValidatedFor) {
  // Absent: validated for nothing, explicitly.
  const Parameters none = parse_parameters("gains: {kp: 1, ki: 2, kd: 0, damping_ns_per_m: 50}\n", "p.yaml");
  EXPECT_FALSE(none.gains_validated.latency_s.has_value());
  EXPECT_FALSE(none.gains_validated.stiffness_n_per_m.has_value());
  EXPECT_EQ(parameters_yaml(none).find("validated"), std::string::npos);
  EXPECT_FALSE(parameters_json(none)["gains"].contains("validated"));

  Parameters p;
  p.gains_validated.latency_s = ValidatedRange{0.02, 0.12};
  p.gains_validated.stiffness_n_per_m = ValidatedRange{300, 3000};
  const Parameters q = parse_parameters(parameters_yaml(p), "p.yaml");
  ASSERT_TRUE(q.gains_validated.latency_s.has_value());
  EXPECT_EQ(q.gains_validated.latency_s->min, 0.02);
  EXPECT_EQ(q.gains_validated.latency_s->max, 0.12);
  ASSERT_TRUE(q.gains_validated.stiffness_n_per_m.has_value());
  EXPECT_EQ(q.gains_validated.stiffness_n_per_m->max, 3000.0);
  EXPECT_TRUE(q.gains_validated.latency_s->contains(0.12));
  EXPECT_FALSE(q.gains_validated.latency_s->contains(0.121));
  EXPECT_EQ(parameters_json(p)["gains"]["validated"]["latency_s"][1], 0.12);
  EXPECT_EQ(q.gains_validated.command_channel, "");  // not stated: files from before the speed channel
  p.gains_validated.command_channel = "speed";
  EXPECT_EQ(parse_parameters(parameters_yaml(p), "p.yaml").gains_validated.command_channel, "speed");
  EXPECT_EQ(parameters_json(p)["gains"]["validated"]["command_channel"], "speed");
  EXPECT_NE(parameters_error("gains: {validated: {command_channel: udp}}\n")
                .find("key gains.validated.command_channel: expected one of tt, speed"),
            std::string::npos);

  // Bad ranges name the key.
  EXPECT_NE(parameters_error("gains: {validated: {latency_s: [0.12, 0.02]}}\n")
                .find("p.yaml: key gains.validated.latency_s: expected [min, max] with min <= max"),
            std::string::npos);
  EXPECT_NE(parameters_error("gains: {validated: {latency_s: [.nan, 0.1]}}\n").find("key gains.validated.latency_s"),
            std::string::npos);
  EXPECT_NE(parameters_error("gains: {validated: {stiffness_n_per_m: [1, .inf]}}\n")
                .find("key gains.validated.stiffness_n_per_m"),
            std::string::npos);
  EXPECT_NE(parameters_error("gains: {validated: {latency_s: [-0.1, 0.1]}}\n").find("key gains.validated.latency_s"),
            std::string::npos);
  EXPECT_NE(parameters_error("gains: {validated: {latency_s: [0.1]}}\n").find("key gains.validated.latency_s"),
            std::string::npos);
  EXPECT_NE(
      parameters_error("gains: {validated: {latency: [0, 0.1]}}\n").find("key gains.validated.latency: unknown key"),
      std::string::npos)
      << parameters_error("gains: {validated: {latency: [0, 0.1]}}\n");
}

TEST(ParametersFile, ALatencyScheduleRoundTripsAndErrorsNameTheKey) {
  const std::string text =
      "gains:\n  kp: 1.3\n  ki: 32\n  kd: 0\n  damping_ns_per_m: 23\n  reference_latency_s: 0.02\n"
      "  by_latency:\n"
      "    - {reference_latency_s: 0.06, kp: 1.4, ki: 0.5, kd: 0.05, damping_ns_per_m: 100, "
      "reference_stiffness_n_per_m: 1000}\n"
      "    - {reference_latency_s: 0.12, kp: 0.1, ki: 0.8, kd: 0.05, damping_ns_per_m: 124}\n"
      "  validated: {latency_s: [0.02, 0.12]}\n";
  const Parameters p = parse_parameters(text, "p.yaml");
  ASSERT_EQ(p.gains.by_latency_count, 2);
  EXPECT_EQ(p.gains.damping_ns_per_m, 23.0);
  EXPECT_EQ(p.gains.by_latency[0].reference_latency_s, 0.06);
  EXPECT_EQ(p.gains.by_latency[0].reference_stiffness_n_per_m, 1000.0);
  EXPECT_EQ(p.gains.by_latency[1].ki, 0.8);
  EXPECT_EQ(p.gains.by_latency[1].reference_stiffness_n_per_m, 0.0);
  // Written and read again: the same schedule; JSON alike.
  const Parameters q = parse_parameters(parameters_yaml(p), "q.yaml");
  ASSERT_EQ(q.gains.by_latency_count, 2);
  for (int i = 0; i < 2; ++i) {
    const GainSet& a = p.gains.by_latency[static_cast<std::size_t>(i)];
    const GainSet& b = q.gains.by_latency[static_cast<std::size_t>(i)];
    EXPECT_EQ(a.kp, b.kp);
    EXPECT_EQ(a.ki, b.ki);
    EXPECT_EQ(a.kd, b.kd);
    EXPECT_EQ(a.damping_ns_per_m, b.damping_ns_per_m);
    EXPECT_EQ(a.reference_stiffness_n_per_m, b.reference_stiffness_n_per_m);
    EXPECT_EQ(a.reference_latency_s, b.reference_latency_s);
  }
  const auto j = parameters_json(p)["gains"];
  ASSERT_EQ(j["by_latency"].size(), 2u);
  EXPECT_EQ(j["by_latency"][1]["damping_ns_per_m"], 124.0);
  EXPECT_FALSE(parameters_json(parse_parameters("gains: {kp: 1}\n", "p.yaml"))["gains"].contains("by_latency"));
  // A later gains section names its own schedule: no sets left over from an earlier file.
  const auto file = std::filesystem::temp_directory_path() / ("hrcscan_later_" + std::to_string(getpid()) + ".yaml");
  std::ofstream(file) << "gains: {kp: 2, ki: 1, kd: 0, damping_ns_per_m: 50}\n";
  Parameters merged = p;
  merge_parameters(file, merged);
  std::filesystem::remove(file);
  EXPECT_EQ(merged.gains.by_latency_count, 0);
  EXPECT_EQ(merged.gains.kp, 2.0);

  const std::string head = "gains: {kp: 1, ki: 1, kd: 0, damping_ns_per_m: 50, reference_latency_s: 0.02, by_latency: ";
  EXPECT_NE(parameters_error("gains: {kp: 1, by_latency: [{reference_latency_s: 0.06, kp: 1, ki: 1, kd: 0, "
                             "damping_ns_per_m: 50}]}\n")
                .find("p.yaml: key gains.reference_latency_s: required (> 0) with by_latency"),
            std::string::npos);
  EXPECT_NE(parameters_error(head + "[{reference_latency_s: 0.02, kp: 1, ki: 1, kd: 0, damping_ns_per_m: 50}]}\n")
                .find("key gains.by_latency[0].reference_latency_s: expected more than 0.02 s"),
            std::string::npos)
      << parameters_error(head + "[{reference_latency_s: 0.02, kp: 1, ki: 1, kd: 0, damping_ns_per_m: 50}]}\n");
  EXPECT_NE(parameters_error(head + "[{reference_latency_s: 0.06, kp: 1, ki: 1, kd: 0}]}\n")
                .find("key gains.by_latency[0].damping_ns_per_m"),
            std::string::npos);
  EXPECT_NE(parameters_error(head + "[{reference_latency_s: 0.06, kp: 1, ki: 1, kd: 0, damping_ns_per_m: 50, b: 3}]}\n")
                .find("key gains.by_latency[0].b: unknown key"),
            std::string::npos);
  EXPECT_NE(parameters_error(head + "{kp: 1}}\n").find("key gains.by_latency: expected a list of gain sets"),
            std::string::npos);
  EXPECT_NE(parameters_error(head + "[3]}\n").find("key gains.by_latency[0]: expected a mapping"), std::string::npos);
  std::string many = head + "[";
  for (int i = 0; i < ForceGains::kMaxLatencySets + 1; ++i)
    many += std::string(i ? ", " : "") + "{reference_latency_s: 0." + std::to_string(3 + i) +
            ", kp: 1, ki: 1, kd: 0, damping_ns_per_m: 50}";
  EXPECT_NE(parameters_error(many + "]}\n").find("key gains.by_latency: expected at most"), std::string::npos);
}

TEST(ParametersFile, ProvenanceNamesTheFileOfEachSection) {
  const Parameters d;
  EXPECT_TRUE(d.from_file.load.empty());
  EXPECT_TRUE(d.from_file.friction.empty());
  EXPECT_TRUE(d.from_file.gains.empty());
  const Parameters f = parse_parameters("friction: {mu_k: 0.6}\n", "f.yaml");  // the default's value, from a file
  EXPECT_EQ(f.from_file.friction, "f.yaml");
  EXPECT_TRUE(f.from_file.load.empty());
  EXPECT_TRUE(f.from_file.gains.empty());

  // A later gains section replaces what the gains were validated for, even when it does not say.
  const auto dir = std::filesystem::temp_directory_path() / ("hrcscan_params_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "a.yaml") << "load: {gravity_n: 1}\ngains: {kp: 1, validated: {latency_s: [0, 0.2]}}\n";
  std::ofstream(dir / "b.yaml") << "gains: {kp: 2}\n";
  Parameters m;
  merge_parameters(dir / "a.yaml", m);
  EXPECT_TRUE(m.gains_validated.latency_s.has_value());
  EXPECT_EQ(m.from_file.load, (dir / "a.yaml").string());
  merge_parameters(dir / "b.yaml", m);
  EXPECT_FALSE(m.gains_validated.latency_s.has_value());
  EXPECT_EQ(m.from_file.gains, (dir / "b.yaml").string());
  EXPECT_EQ(m.from_file.load, (dir / "a.yaml").string());
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace hrcscan
