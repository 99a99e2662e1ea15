// The conditions a study runs under: contact damping (undamped springs besides the
// phantoms) and the command channel (the speed channel's delay in place of the lookahead).

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/io/input_error.hpp"
#include "experiments/study/run_conditions.hpp"

namespace hrcscan::experiments {
namespace {

const std::string kData = HRCSCAN_DATA_DIR;

TEST(RunConditions, DampingVariantsReplaceThePhantomsOrKeepIt) {
  const Scenario belly = load_scenario(kData + "/scenarios/tune_belly.yaml");
  RunConditions c;
  c.stiffness_n_per_m = {300.0, 10000.0};
  c.contact_damping_ns_per_m = {std::nan(""), 0.0};
  const auto v = expand_conditions({belly}, c);
  ASSERT_EQ(v.size(), 4u);  // stiffness outside, damping inside
  EXPECT_EQ(v[0].stiffness_n_per_m, 300.0);
  EXPECT_EQ(v[0].contact_damping_ns_per_m, belly.world.phantom.damping_ns_per_m);
  EXPECT_EQ(v[0].scenario.world.phantom.damping_ns_per_m, belly.world.phantom.damping_ns_per_m);
  EXPECT_EQ(v[1].contact_damping_ns_per_m, 0.0);
  EXPECT_EQ(v[1].scenario.world.phantom.damping_ns_per_m, 0.0);
  EXPECT_EQ(v[3].stiffness_n_per_m, 10000.0);
  EXPECT_NE(v[1].label.find("c 0 N·s/m"), std::string::npos) << v[1].label;
  EXPECT_NE(v[0].label, v[1].label);  // every variant named apart
}

TEST(RunConditions, WithoutADampingListTheLabelsStayAsBefore) {
  RunConditions c;
  c.stiffness_n_per_m = {3000.0};
  const auto v = expand_conditions({load_scenario(kData + "/scenarios/tune_belly.yaml")}, c);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].label.find(" c "), std::string::npos) << v[0].label;
}

TEST(RunConditions, TheSpeedChannelTakesTheLatencyAsItsDelay) {
  const Scenario belly = load_scenario(kData + "/scenarios/tune_belly.yaml");
  RunConditions c;
  c.channel = CommandChannel::kSpeed;
  c.lookahead_s = {0.0, 0.03};  // a delay may be 0; a TT lookahead may not
  const auto v = expand_conditions({belly}, c);
  ASSERT_EQ(v.size(), 2u);
  for (const auto& x : v) {
    EXPECT_EQ(x.scenario.world.timing.command_channel, CommandChannel::kSpeed);
    EXPECT_EQ(x.scenario.world.timing.lookahead_s, belly.world.timing.lookahead_s);  // untouched
  }
  EXPECT_EQ(v[1].scenario.world.timing.speed_delay_s, 0.03);
  EXPECT_EQ(v[1].lookahead_s, 0.03);
  // Gains are chosen by the delay + one period (RobotTiming::equivalent_latency_s).
  EXPECT_DOUBLE_EQ(equivalent_latency(CommandChannel::kSpeed, 0.03, 0.02), 0.05);
  EXPECT_DOUBLE_EQ(equivalent_latency(CommandChannel::kTt, 0.03, 0.02), 0.03);
  EXPECT_DOUBLE_EQ(v[1].scenario.world.timing.equivalent_latency_s(0.02), 0.05);

  RunConditions tt;
  tt.lookahead_s = {0.0};
  EXPECT_THROW(expand_conditions({belly}, tt), InputError);
}

TEST(RunConditions, SetCommandLatencyFollowsTheVariantsChannel) {
  RunConditions c;
  c.lookahead_s = {0.05};
  auto v = expand_conditions({load_scenario(kData + "/scenarios/tune_belly.yaml")}, c).front();
  set_command_latency(v, 0.2);
  EXPECT_EQ(v.scenario.world.timing.lookahead_s, 0.2);
  v.scenario.world.timing.command_channel = CommandChannel::kSpeed;
  set_command_latency(v, 0.04);
  EXPECT_EQ(v.scenario.world.timing.speed_delay_s, 0.04);
  EXPECT_EQ(v.scenario.world.timing.lookahead_s, 0.2);
  EXPECT_EQ(v.lookahead_s, 0.04);
}

TEST(RunConditions, DampingListParsesOwnAndNumbers) {
  const auto d = parse_damping_list("own,0,50", "--damping");
  ASSERT_EQ(d.size(), 3u);
  EXPECT_TRUE(std::isnan(d[0]));
  EXPECT_EQ(d[1], 0.0);
  EXPECT_EQ(d[2], 50.0);
  EXPECT_THROW(parse_damping_list("-1", "--damping"), InputError);
  EXPECT_THROW(parse_damping_list("own,,0", "--damping"), InputError);
  EXPECT_THROW(parse_damping_list("soft", "--damping"), InputError);
  try {
    parse_damping_list("0,x", "--damping");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--damping"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hrcscan::experiments
