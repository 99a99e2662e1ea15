// deploy's preflight (core/deploy/deploy_preflight.hpp): provenance, not values,
// decides; each explicit choice takes effect and is reported; the gains' validated
// latency range is compared with the timing's command latency (lookahead + jitter/2).

#include <gtest/gtest.h>

#include <cstdio>

#include "core/control/force_loop_margin.hpp"
#include "core/io/input_error.hpp"
#include "core/deploy/deploy_preflight.hpp"

namespace hrcscan {
namespace {

/// A deploy config whose load, friction and gains (validated for [lo, hi] s) came from files.
deploy::DeployConfig from_files(double lo = 0.02, double hi = 0.12) {
  deploy::DeployConfig c;
  c.params.load.gravity_n = 3.0;
  c.params.from_file = {"load.yaml", "friction.yaml", "gains.yaml"};
  c.params.gains_validated.latency_s = ValidatedRange{lo, hi};
  c.speed_delay_given = true;  // as a deploy file that names it (robot.speed_delay_s or the timing's)
  return c;
}

std::string refusal(deploy::DeployConfig c, const RobotTiming& t, const deploy::DeployChoices& ch = {}) {
  try {
    deploy::apply_deploy_preflight(c, t, ch, "deploy.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(DeployPreflight, EverythingFromFilesAndCoveredRunsWithoutNotes) {
  deploy::DeployConfig c = from_files();
  const auto notes = deploy::apply_deploy_preflight(c, RobotTiming{}, {}, "deploy.yaml");
  EXPECT_TRUE(notes.empty());
  EXPECT_EQ(c.params.load.gravity_n, 3.0);
  EXPECT_TRUE(c.controller.friction.enabled);
}

TEST(DeployPreflight, DefaultValuesThatCameFromNoFileAreRefused) {
  deploy::DeployConfig c = from_files();
  c.params.from_file.friction.clear();  // μ = 0.6 is the default's value: still not from a file
  const std::string err = refusal(c, RobotTiming{});
  EXPECT_EQ(err.find("deploy.yaml: refused to run on the robot: no friction section"), 0u) << err;
  EXPECT_NE(err.find("hrcscan identify-friction"), std::string::npos) << err;
  EXPECT_EQ(err.find("load"), std::string::npos) << err;
}

TEST(DeployPreflight, ExplicitChoicesTakeEffectAndAreReported) {
  deploy::DeployConfig c = from_files();
  c.params.from_file.friction.clear();
  const auto notes = deploy::apply_deploy_preflight(
      c, RobotTiming{}, {.no_load_compensation = true, .no_friction_compensation = true}, "deploy.yaml");
  ASSERT_EQ(notes.size(), 2u);
  EXPECT_EQ(c.params.load.gravity_n, 0.0);  // the file's load is not used
  EXPECT_FALSE(c.controller.friction.enabled);
  // Friction switched off in the controller configuration needs no μ either, and is reported.
  deploy::DeployConfig d = from_files();
  d.params.from_file.friction.clear();
  d.controller.friction.enabled = false;
  const auto n = deploy::apply_deploy_preflight(d, RobotTiming{}, {}, "deploy.yaml");
  ASSERT_EQ(n.size(), 1u);
  EXPECT_NE(n[0].find("friction.enabled: false"), std::string::npos);
}

TEST(DeployPreflight, TheCommandLatencyIncludesHalfTheJitter) {
  RobotTiming t;
  t.lookahead_s = 0.11;
  EXPECT_EQ(refusal(from_files(0.02, 0.12), t), "");
  t.jitter_s = 0.03;  // 0.11 + 0.015 = 0.125 > 0.12
  const std::string err = refusal(from_files(0.02, 0.12), t);
  EXPECT_NE(err.find("gains.yaml were validated for a command latency of [0.02, 0.12] s, its command latency is "
                     "0.125 s"),
            std::string::npos)
      << err;
  deploy::DeployConfig c = from_files(0.02, 0.12);
  const auto notes = deploy::apply_deploy_preflight(c, t, {.allow_unvalidated_gains = true}, "deploy.yaml");
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("--allow-unvalidated-gains"), std::string::npos);
}

// No default standing in for what must be identified: the speed channel's delay chooses the
// gains and sets the touch's coast, so deploy refuses a file that does not name it.
TEST(DeployPreflight, TheSpeedChannelsDelayMustBeGiven) {
  RobotTiming speed;
  speed.command_channel = CommandChannel::kSpeed;
  deploy::DeployConfig c = from_files(0.02, 0.12);
  c.params.gains_validated.command_channel = "speed";
  EXPECT_EQ(refusal(c, speed), "");
  c.speed_delay_given = false;
  const std::string err = refusal(c, speed);
  EXPECT_NE(err.find("the speed channel's command delay is not given"), std::string::npos) << err;
  EXPECT_NE(err.find("hrcscan identify-latency --robot <this file> --channel speed"), std::string::npos) << err;
  c.params.gains_validated.command_channel.clear();
  EXPECT_EQ(refusal(c, RobotTiming{}), "");  // TT: its lookahead is a setting
}

TEST(DeployPreflight, GainsValidatedThroughAnotherChannelAreRefused) {
  RobotTiming speed;
  speed.command_channel = CommandChannel::kSpeed;
  speed.speed_delay_s = 0.03;  // chosen by 0.03 + one period = 0.05 s
  // A file that states no channel was tuned on TT.
  std::string err = refusal(from_files(0.02, 0.12), speed);
  EXPECT_NE(err.find("validated through the tt command channel (gains.validated.command_channel: not stated, so tt)"),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("hrcscan tune --channel speed"), std::string::npos) << err;
  deploy::DeployConfig c = from_files(0.02, 0.12);
  c.params.gains_validated.command_channel = "speed";
  EXPECT_EQ(refusal(c, speed), "");
  EXPECT_NE(refusal(c, RobotTiming{}).find("through the speed command channel"), std::string::npos);
  // The explicit escape is a note, as for the latency.
  deploy::DeployConfig d = from_files(0.02, 0.12);
  const auto notes = deploy::apply_deploy_preflight(d, speed, {.allow_unvalidated_gains = true}, "deploy.yaml");
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("command channel"), std::string::npos) << notes[0];
}

TEST(DeployPreflight, PrintsTheComputedMarginOverTheValidatedStiffness) {
  deploy::DeployConfig c = from_files(0.02, 0.12);
  RobotTiming t;
  t.lookahead_s = 0.06;
  EXPECT_TRUE(deploy::apply_deploy_preflight(c, t, {}, "deploy.yaml").empty());  // a figure, not a choice
  EXPECT_EQ(deploy::stability_margin_in_use(c, t), "");  // no validated stiffness range: nothing to compute over
  c.params.gains_validated.stiffness_n_per_m = ValidatedRange{300.0, 3000.0};
  const std::string line = deploy::stability_margin_in_use(c, t);
  const double dampings[] = {0.0};
  const WorstMargin w =
      worst_force_loop_margin(c.params.gains, c.controller, 0.06, t.ft_period_s, {300.0, 3000.0}, dampings, 0.0);
  char figure[64];
  std::snprintf(figure, sizeof figure, "gain margin %.3g", w.margins.gain_margin);
  EXPECT_EQ(line.find("stability (undamped contact): "), 0u) << line;
  EXPECT_NE(line.find(figure), std::string::npos) << line;
  EXPECT_NE(line.find("behind 0.06 s over 300-3000 N/m"), std::string::npos) << line;
  EXPECT_NE(line.find("hrcscan tune"), std::string::npos) << line;
}

}  // namespace
}  // namespace hrcscan
