// What a stop holds and records: the measured pose before the first good tick,
// the retract's targets tick by tick, the stop's keys in the controller YAML, the
// tick log's new columns (still read by replay) and the deploy summary JSON.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "controller_fixture.hpp"
#include "core/config/controller_config_file.hpp"
#include "core/io/input_error.hpp"
#include "core/log/tick_log.hpp"
#include "core/deploy/deploy_summary.hpp"

namespace hrcscan {
namespace {

using test::make_input;
using test::start_pose;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDt = 0.02;

ControllerConfig unfiltered() {
  ControllerConfig cfg;
  cfg.ft_filter.type = FtFilterType::kNone;
  cfg.orientation.enabled = false;
  return cfg;
}

TEST(StopBeforeFirstGoodTick, HoldsTheMeasuredPoseNotTheOrigin) {
  HybridController c(unfiltered(), Parameters{});
  c.trigger_stop(SafetyReason::kDriverFault);  // e.g. a driver failed during start-up
  Pose p = start_pose();
  const ControllerOutput out = c.step(make_input(0.0, p), kDt);
  EXPECT_EQ(out.safety, SafetyReason::kDriverFault);
  EXPECT_EQ(out.stop_action, StopAction::kHold);
  EXPECT_LT((out.cmd_RB.p - p.p).norm(), 1e-15);
  // The hold pose stays the first one measured.
  p.p.x() += 0.01;
  EXPECT_LT((c.step(make_input(0.02, p), kDt).cmd_RB.p - start_pose().p).norm(), 1e-15);
}

TEST(StopBeforeFirstGoodTick, NoValidPoseYetLogsNaNThenTheFirstValidOne) {
  HybridController c(unfiltered(), Parameters{});
  Pose bad = start_pose();
  bad.p.z() = kNaN;
  const ControllerOutput first = c.step(make_input(0.0, bad), kDt);
  EXPECT_EQ(first.safety, SafetyReason::kPoseInvalid);
  EXPECT_EQ(first.stop_action, StopAction::kHold);
  EXPECT_TRUE(std::isnan(first.cmd_RB.p.x()));  // not the origin: no pose is known
  const ControllerOutput second = c.step(make_input(0.02, start_pose()), kDt);
  EXPECT_LT((second.cmd_RB.p - start_pose().p).norm(), 1e-15);
}

TEST(StopBeforeFirstGoodTick, BadForceOnTheFirstTickHoldsTheMeasuredPose) {
  HybridController c(unfiltered(), Parameters{});
  const ControllerOutput out = c.step(make_input(0.0, start_pose(), Vec3(kNaN, 0, 0)), kDt);
  EXPECT_EQ(out.safety, SafetyReason::kFtInvalid);
  EXPECT_LT((out.cmd_RB.p - start_pose().p).norm(), 1e-15);
}

// Tool down: −tool Z is +Z of RB. A constant 30 N reading: the retract never releases,
// commands 1 mm per tick up to 10 mm, waits for the robot, then holds.
TEST(Retract, BoundedSpeedAndDistanceThenHoldOnArrival) {
  HybridController c(unfiltered(), Parameters{});
  c.step(make_input(0.0, start_pose()), kDt);
  Pose measured = start_pose();
  const Vec3 F(0, 0, -30.0);
  ControllerOutput out = c.step(make_input(0.02, measured, F), kDt);
  EXPECT_EQ(out.safety, SafetyReason::kForceLimitRaw);
  EXPECT_NEAR(out.safety_value, 30.0, 1e-12);
  ASSERT_EQ(out.stop_action, StopAction::kRetract);
  EXPECT_NEAR(out.cmd_RB.p.z() - start_pose().p.z(), 0.001, 1e-12);
  EXPECT_LT(out.cmd_RB.q.angularDistance(start_pose().q), 1e-12);
  for (int k = 2; k <= 10; ++k) {
    out = c.step(make_input(0.02 * (k + 1), measured, F), kDt);  // the robot lags: not moved yet
    ASSERT_EQ(out.stop_action, StopAction::kRetract) << k;
    EXPECT_NEAR(out.cmd_RB.p.z() - start_pose().p.z(), 0.001 * k, 1e-12);
    EXPECT_NEAR(out.retract_m, 0.001 * k, 1e-12);
  }
  // Full distance commanded: the same target until the robot is within 0.5 mm of it.
  measured.p.z() += 0.009;
  out = c.step(make_input(0.24, measured, F), kDt);
  EXPECT_EQ(out.stop_action, StopAction::kRetract);
  EXPECT_NEAR(out.cmd_RB.p.z() - start_pose().p.z(), 0.01, 1e-12);
  measured.p.z() += 0.0006;
  out = c.step(make_input(0.26, measured, F), kDt);
  EXPECT_EQ(out.stop_action, StopAction::kHold);
  EXPECT_LT((out.cmd_RB.p - measured.p).norm(), 1e-15);
  EXPECT_EQ(out.safety, SafetyReason::kForceLimitRaw);  // the reason stays latched
  EXPECT_EQ(c.step(make_input(0.28, measured, F), kDt).stop_action, StopAction::kHold);
}

TEST(Retract, ARobotThatNeverArrivesIsHeldAfterTheSettleTime) {
  HybridController c(unfiltered(), Parameters{});
  c.step(make_input(0.0, start_pose()), kDt);
  int retract_ticks = 0;
  ControllerOutput out;
  for (int k = 1; k < 100; ++k) {
    out = c.step(make_input(0.02 * k, start_pose(), Vec3(0, 0, -30.0)), kDt);
    retract_ticks += out.stop_action == StopAction::kRetract;
  }
  EXPECT_EQ(out.stop_action, StopAction::kHold);
  EXPECT_EQ(retract_ticks, 10 + 24);  // 10 mm at 1 mm/tick, then 0.5 s (the 25th tick holds)
}

TEST(Retract, EndsBelowTheReleaseForceAndOnARobotFault) {
  {
    HybridController c(unfiltered(), Parameters{});
    c.step(make_input(0.0, start_pose()), kDt);
    EXPECT_EQ(c.step(make_input(0.02, start_pose(), Vec3(0, 0, -25.0)), kDt).stop_action, StopAction::kRetract);
    EXPECT_EQ(c.step(make_input(0.04, start_pose(), Vec3(0, 0, -3.0)), kDt).stop_action, StopAction::kRetract);
    EXPECT_EQ(c.step(make_input(0.06, start_pose(), Vec3(0, 0, -0.9)), kDt).stop_action, StopAction::kHold);
  }
  {
    HybridController c(unfiltered(), Parameters{});
    c.step(make_input(0.0, start_pose()), kDt);
    EXPECT_EQ(c.step(make_input(0.02, start_pose(), Vec3(0, 0, -25.0)), kDt).stop_action, StopAction::kRetract);
    c.trigger_stop(SafetyReason::kDriverFault, TrustedInputs::kNone);  // the robot failed now
    const ControllerOutput out = c.step(make_input(0.04, start_pose(), Vec3(0, 0, -25.0)), kDt);
    EXPECT_EQ(out.stop_action, StopAction::kHold);
    EXPECT_EQ(out.safety, SafetyReason::kForceLimitRaw);  // the first reason is kept
  }
}

TEST(Retract, FigureOfEachReflex) {
  ControllerConfig cfg = unfiltered();
  cfg.mode = ControlMode::kTeleoperation;
  cfg.safety.max_translation_per_tick_m = 0.005;
  HybridController c(cfg, Parameters{});
  HapticSample h;
  h.button = true;
  c.step(make_input(0.0, start_pose(), Vec3::Zero(), h), kDt);
  h.p_TB.x() = 0.002;  // ×4 = 8 mm in one tick
  const ControllerOutput out = c.step(make_input(0.02, start_pose(), Vec3::Zero(), h), kDt);
  EXPECT_EQ(out.safety, SafetyReason::kTranslationStep);
  EXPECT_NEAR(out.safety_value, 0.008, 1e-12);
  EXPECT_STREQ(safety_value_unit(out.safety), "m");
  EXPECT_EQ(out.stop_action, StopAction::kHold);  // free space: nothing to relieve
}

std::string config_error(const std::string& yaml) {
  try {
    parse_controller_config(yaml, "c.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(StopConfig, KeysParseAndAreValidated) {
  const ControllerConfig d = load_controller_config(std::string(HRCSCAN_DATA_DIR) + "/config/controller.yaml");
  const ControllerConfig compiled;
  EXPECT_EQ(d.safety.on_stop_in_contact, StopInContact::kRetract);
  EXPECT_EQ(d.safety.retract_speed_m_per_s, compiled.safety.retract_speed_m_per_s);
  EXPECT_EQ(d.safety.retract_max_m, compiled.safety.retract_max_m);
  EXPECT_EQ(d.safety.retract_release_force_n, compiled.safety.retract_release_force_n);
  EXPECT_EQ(d.safety.retract_settle_s, compiled.safety.retract_settle_s);
  const ControllerConfig c = parse_controller_config(
      "safety: {on_stop_in_contact: hold, retract_speed_m_per_s: 0.02, retract_max_m: 0.005, "
      "retract_release_force_n: 0.5, retract_settle_s: 1}",
      "c.yaml");
  EXPECT_EQ(c.safety.on_stop_in_contact, StopInContact::kHold);
  EXPECT_EQ(c.safety.retract_speed_m_per_s, 0.02);
  EXPECT_EQ(c.safety.retract_max_m, 0.005);
  EXPECT_EQ(c.safety.retract_release_force_n, 0.5);
  EXPECT_EQ(c.safety.retract_settle_s, 1.0);
  EXPECT_NE(config_error("safety: {on_stop_in_contact: flee}")
                .find("key safety.on_stop_in_contact: expected one of retract, hold"),
            std::string::npos);
  EXPECT_NE(
      config_error("safety: {retract_speed_m_per_s: 1}").find("safety.retract_speed_m_per_s: expected a number in"),
      std::string::npos);
  EXPECT_NE(config_error("safety: {retract_max_m: 0.2}").find("safety.retract_max_m"), std::string::npos);
  EXPECT_NE(config_error("safety: {retract_release_force_n: 25}").find("must be below max_force_n"), std::string::npos);
  EXPECT_NE(config_error("period_s: 0.5\nsafety: {retract_speed_m_per_s: 0.1}").find("max_translation_per_tick_m"),
            std::string::npos);
}

TEST(StopLog, NewColumnsAreWrittenAndReplayReadsTheLog) {
  const auto path = std::filesystem::temp_directory_path() / "hrcscan_stop_log.csv";
  {
    std::ofstream f(path);
    TickLogWriter w(f);
    HybridController c(unfiltered(), Parameters{});
    for (int k = 0; k < 4; ++k) {
      const ControllerInput in = make_input(0.02 * k, start_pose(), Vec3(0, 0, k == 2 ? -30.0 : 0.0));
      w.write(in, c.step(in, kDt));
    }
  }
  std::ifstream f(path);
  std::string header, row;
  std::getline(f, header);
  for (const char* col : {"safety", "safety_value", "stop_action", "f_bound", "retract_m"})
    EXPECT_NE(header.find(col), std::string::npos) << col;
  std::getline(f, row);
  EXPECT_NE(row.find(",ok,nan,none,"), std::string::npos) << row;
  std::getline(f, row);
  std::getline(f, row);
  EXPECT_NE(row.find(",force_limit_raw,30,retract,30,0.001"), std::string::npos) << row;
  const std::vector<ControllerInput> rows = read_tick_log_inputs(path);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[2].ft_SS.force.z(), -30.0);
  std::filesystem::remove(path);
}

TEST(DeploySummary, NamesTheReflexAndItsFigureAndIsWrittenAtomically) {
  SessionResult r;
  r.ticks = 250;
  r.stop = SafetyReason::kForceLimitRaw;
  r.stop_value = 41.2;
  r.stop_figure = "force_limit_raw 41.2 N";
  r.reason = "protective stop: force_limit_raw (t = 4.98 s): force_limit_raw 41.2 N";
  r.stop_t = 4.98;
  r.stop_action = StopAction::kHold;
  r.retract_m = 0.003;
  r.retract_end_t = 5.06;
  r.peak_force_bound_n = 41.2;
  const auto dir = std::filesystem::temp_directory_path() / "hrcscan_deploy_summary";
  std::filesystem::create_directories(dir);
  const auto log = dir / "deploy.csv";
  const auto path = deploy::deploy_summary_path(log);
  EXPECT_EQ(path, dir / "deploy.summary.json");
  deploy::write_deploy_summary(path, r, 0.02, log);
  std::ifstream f(path);
  const nlohmann::json j = nlohmann::json::parse(f);
  EXPECT_EQ(j["ended"], "stopped");
  EXPECT_EQ(j["stop_reason"], "force_limit_raw");
  EXPECT_EQ(j["stop_reflex"], "force_limit_raw 41.2 N");
  EXPECT_EQ(j["stop_value"], 41.2);
  EXPECT_EQ(j["stop_unit"], "N");
  EXPECT_EQ(j["stop_action"], "hold");
  EXPECT_EQ(j["retract_m"], 0.003);
  EXPECT_EQ(j["duration_s"], 5.0);
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);  // no temp file left behind
  // A clean run: no figure, nulls.
  const nlohmann::json clean = nlohmann::json::parse(deploy::deploy_summary_json(SessionResult{}, 0.02, log));
  EXPECT_EQ(clean["ended"], "done");
  EXPECT_TRUE(clean["stop_value"].is_null());
  EXPECT_TRUE(clean["ft"].is_null());  // no stream figures given
  EXPECT_TRUE(clean["haptic"].is_null());
  EXPECT_TRUE(clean["gains"].is_null());  // not known
  drivers::NetFtStats ft;
  ft.records = 500;
  ft.dropped = 2;
  drivers::HapticUdpStats haptic;
  haptic.packets = 40;
  haptic.bad_mac = 3;
  haptic.replayed = 1;
  deploy::DeployRunExtras extras;
  extras.ft = &ft;
  extras.haptic = &haptic;
  const nlohmann::json streams = nlohmann::json::parse(deploy::deploy_summary_json(SessionResult{}, 0.02, log, extras));
  EXPECT_EQ(streams["ft"]["records"], 500);
  EXPECT_EQ(streams["ft"]["dropped"], 2);
  EXPECT_EQ(streams["haptic"]["packets"], 40);
  EXPECT_EQ(streams["haptic"]["rejected"], 4);  // bad MAC + replayed
  EXPECT_EQ(streams["haptic"]["bad_mac"], 3);
  extras.gains = "the set for 0.12 s of the 4 in the latency schedule of tuned.yaml";
  EXPECT_EQ(nlohmann::json::parse(deploy::deploy_summary_json(SessionResult{}, 0.02, log, extras))["gains"],
            extras.gains);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace hrcscan
