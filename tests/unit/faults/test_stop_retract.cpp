// Relieve, then hold: after a force stop (or any stop in contact) the tool backs
// off along −tool Z at a bounded speed until |F| < 1 N or by at most the set
// distance, then the Session holds. Against a 1-D spring robot behind a delay.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/io/csv_table.hpp"
#include "core/log/tick_log.hpp"
#include "core/robot/session.hpp"
#include "spring_robot.hpp"

namespace hrcscan {
namespace {

using test::SpringRobotWorld;

struct StopRun {
  SessionResult result;
  int stop_tick = -1, retract_ticks = 0, hold_ticks = 0;
  double max_retract_m = 0.0;
  double z_at_stop = 0.0;  ///< the measured tool height at the stop tick
};

// Runs the Session until it ends; marks the stop time in the world's ground truth.
StopRun run_session(SpringRobotWorld& world, HybridController& controller, double duration_s, bool end_on_stop = true) {
  SessionOptions opt;
  opt.duration_s = duration_s;
  opt.end_on_stop = end_on_stop;
  Session session(world, world, world, world, controller, opt);
  StopRun run;
  int tick = 0;
  session.set_observer([&](const ControllerInput& in, const ControllerOutput& out) {
    if (out.safety != SafetyReason::kOk && run.stop_tick < 0) {
      run.stop_tick = tick;
      world.stop_t_s = in.t;
      run.z_at_stop = in.tcp_RB.p.z();
    }
    if (out.stop_action == StopAction::kRetract) ++run.retract_ticks;
    if (out.stop_action == StopAction::kHold) ++run.hold_ticks;
    run.max_retract_m = std::max(run.max_retract_m, out.retract_m);
    ++tick;
  });
  run.result = session.run();
  return run;
}

// Teleoperation only: the operator pushes the probe down at 10 mm/s (force not
// controlled), so the contact force rises 4 N per tick on 20 000 N/m.
ControllerConfig pushed_config() {
  ControllerConfig cfg;
  cfg.mode = ControlMode::kTeleoperation;
  cfg.ft_filter.cutoff_hz = 0.5;  // the paper scenarios' filter
  cfg.orientation.enabled = false;
  return cfg;
}

Pose above_surface(double gap_m, double surface_z = 0.29) {
  Pose p = test::start_pose();
  p.p.z() = surface_z + gap_m;
  return p;
}

void push_down(SpringRobotWorld& world, double speed_m_per_s) {
  world.haptic_button = true;
  world.haptic_y_speed_m_per_s = -speed_m_per_s / 4.0;  // TB y → RB z, scale 4
}

// The lead's target case: a rigid 20 000 N/m surface. The raw limit stops within the
// tick, the retract relieves the contact within 0.5 s, the Session then holds. With a
// target playing the tick after it is sent (the simulator's inner loop) the true peak
// stays within max_force_n + 5 N; each further tick of command delay adds a tick of
// approach (4 N here) that no controller-side reflex can take back.
TEST(StopRetract, RigidSurfaceRelievedWithinHalfASecondAndThenHeld) {
  for (int delay : {0, 1, 2}) {
    SpringRobotWorld world(above_surface(0.002));
    world.delay_ticks = delay;
    push_down(world, 0.01);
    HybridController controller(pushed_config(), Parameters{});
    const StopRun run = run_session(world, controller, 5.0);
    ASSERT_GE(run.stop_tick, 0) << "delay " << delay;
    EXPECT_EQ(run.result.stop, SafetyReason::kForceLimitRaw) << "delay " << delay;
    EXPECT_GT(run.result.stop_value, 20.0);
    EXPECT_LT(run.result.stop_value, 24.5);  // the check fires in the tick the limit is crossed
    EXPECT_NE(run.result.stop_figure.find("force_limit_raw "), std::string::npos) << run.result.stop_figure;
    EXPECT_NE(run.result.stop_figure.find(" N"), std::string::npos) << run.result.stop_figure;
    EXPECT_LE(world.true_peak_n, 25.0 + 4.0 * delay) << "delay " << delay;
    ASSERT_FALSE(std::isnan(world.first_below_1n_after_stop_s)) << "delay " << delay;
    EXPECT_LE(world.first_below_1n_after_stop_s - world.stop_t_s, 0.5) << "delay " << delay;
    // Retract targets went out, each step at most speed·dt; then hold(), nothing sent after.
    EXPECT_GE(run.retract_ticks, 1);
    EXPECT_LE(world.max_target_step_m, 0.05 * 0.02 + 1e-12);
    EXPECT_LE(run.max_retract_m, 0.01 + 1e-12);
    EXPECT_GE(world.holds, 1);
    EXPECT_EQ(world.targets_after_hold, 0);
    EXPECT_EQ(run.result.stop_action, StopAction::kHold);
    EXPECT_TRUE(controller.stopped());
    EXPECT_EQ(controller.stop_reason(), SafetyReason::kForceLimitRaw);  // stays latched
    EXPECT_LT(world.contact_n(world.z(), world.now()), 1.0);
    std::printf("delay %d ticks: stop at %s, true peak %.1f N, |F| < 1 N %.0f ms after the stop, retract %.1f mm\n",
                delay, run.result.stop_figure.c_str(), world.true_peak_n,
                1e3 * (world.first_below_1n_after_stop_s - world.stop_t_s), 1e3 * run.result.retract_m);
  }
}

// The same with safety.on_stop_in_contact: hold, the behaviour before: the probe stays pressed.
TEST(StopRetract, HoldModeKeepsPressing) {
  SpringRobotWorld world(above_surface(0.002));
  push_down(world, 0.01);
  ControllerConfig cfg = pushed_config();
  cfg.safety.on_stop_in_contact = StopInContact::kHold;
  HybridController controller(cfg, Parameters{});
  const StopRun run = run_session(world, controller, 5.0);
  ASSERT_EQ(run.result.stop, SafetyReason::kForceLimitRaw);
  EXPECT_EQ(run.retract_ticks, 0);
  EXPECT_GT(world.contact_n(world.z(), world.now()), 15.0);
}

// A stiff surface moving up into a resting probe (a patient) at 10 mm/s: relieved and held.
TEST(StopRetract, RisingSurfaceRelieved) {
  SpringRobotWorld world(above_surface(0.003));
  world.surface_speed_m_per_s = 0.01;
  HybridController controller(pushed_config(), Parameters{});
  const StopRun run = run_session(world, controller, 5.0);
  ASSERT_GE(run.stop_tick, 0);
  EXPECT_EQ(run.result.stop, SafetyReason::kForceLimitRaw);
  EXPECT_LE(world.true_peak_n, 25.0);
  ASSERT_FALSE(std::isnan(world.first_below_1n_after_stop_s));
  EXPECT_LE(world.first_below_1n_after_stop_s - world.stop_t_s, 0.5);
  EXPECT_EQ(run.result.stop_action, StopAction::kHold);
}

// Settled in contact on a 1000 N/m spring near −5 N, then a fault. Returns the run.
StopRun fault_in_contact(SpringRobotWorld& world, HybridController& controller) {
  world.stiffness_n_per_m = 1000.0;
  return run_session(world, controller, 60.0);
}

ControllerConfig soft_contact_config() {
  ControllerConfig cfg;  // 2 Hz filter: the paper gains settle on 1000 N/m in the 1-D model
  cfg.orientation.enabled = false;
  return cfg;
}

TEST(StopRetract, HapticFaultInContactRetractsOnTheForce) {
  SpringRobotWorld world(above_surface(0.001));
  world.fail_haptic_at_s = 40.0;
  HybridController controller(soft_contact_config(), Parameters{});
  const StopRun run = fault_in_contact(world, controller);
  EXPECT_EQ(run.result.stop, SafetyReason::kDriverFault);
  EXPECT_NE(run.result.reason.find("haptic device: haptic packets stopped"), std::string::npos);
  EXPECT_GE(run.retract_ticks, 1);
  // −5 N on 1000 N/m is 5 mm deep: released (|F| < 1 N, 4 mm up) before the 10 mm.
  EXPECT_LT(run.result.retract_m, 0.008);
  EXPECT_GT(run.result.retract_m, 0.004);
  EXPECT_LT(world.contact_n(world.z(), world.now()), 1.0);
  EXPECT_EQ(run.result.stop_action, StopAction::kHold);
}

TEST(StopRetract, FtFaultInContactRetractsBlindByTheFullDistance) {
  SpringRobotWorld world(above_surface(0.001));
  world.fail_ft_at_s = 40.0;
  HybridController controller(soft_contact_config(), Parameters{});
  const StopRun run = fault_in_contact(world, controller);
  EXPECT_EQ(run.result.stop, SafetyReason::kDriverFault);
  EXPECT_NEAR(run.result.retract_m, 0.01, 1e-12);
  EXPECT_NEAR(world.z() - run.z_at_stop, 0.01, 5e-4);  // the robot got there before hold()
  EXPECT_EQ(world.targets_after_hold, 0);
  EXPECT_EQ(run.result.stop_action, StopAction::kHold);
}

TEST(StopRetract, RobotFaultInContactHolds) {
  SpringRobotWorld world(above_surface(0.001));
  world.fail_robot_at_s = 40.0;
  HybridController controller(soft_contact_config(), Parameters{});
  const StopRun run = fault_in_contact(world, controller);
  EXPECT_EQ(run.result.stop, SafetyReason::kDriverFault);
  EXPECT_EQ(run.retract_ticks, 0);
  EXPECT_GE(world.holds, 1);
}

// A stop on a NaN pose cannot retract on it: it holds (the robot keeps pressing at −5 N).
TEST(StopRetract, InvalidPoseInContactHolds) {
  SpringRobotWorld world(above_surface(0.001));
  world.nan_pose_at_s = 40.0;
  HybridController controller(soft_contact_config(), Parameters{});
  const StopRun run = fault_in_contact(world, controller);
  EXPECT_EQ(run.result.stop, SafetyReason::kPoseInvalid);
  EXPECT_EQ(run.retract_ticks, 0);
  EXPECT_GT(world.contact_n(world.z(), world.now()), 3.0);
}

// Free space: a non-force stop holds as before (nothing to relieve).
TEST(StopRetract, FreeSpaceStopHolds) {
  SpringRobotWorld world(above_surface(0.05));
  world.fail_haptic_at_s = 0.5;
  HybridController controller(soft_contact_config(), Parameters{});
  const StopRun run = run_session(world, controller, 5.0);
  EXPECT_EQ(run.result.stop, SafetyReason::kDriverFault);
  EXPECT_EQ(run.retract_ticks, 0);
}

// The tick log names the reason, its figure, the action and the retract.
TEST(StopRetract, TheTickLogRecordsTheStop) {
  SpringRobotWorld world(above_surface(0.002));
  push_down(world, 0.01);
  HybridController controller(pushed_config(), Parameters{});
  SessionOptions opt;
  opt.duration_s = 5.0;
  Session session(world, world, world, world, controller, opt);
  std::stringstream log;
  TickLogWriter writer(log);
  session.set_sink(&writer);
  const SessionResult r = session.run();
  ASSERT_EQ(r.stop, SafetyReason::kForceLimitRaw);
  std::string header, line, stop_row, last_row;
  std::getline(log, header);
  EXPECT_NE(header.find(",safety,safety_value,stop_action,f_bound,retract_m"), std::string::npos) << header;
  int retract_rows = 0;
  while (std::getline(log, line)) {
    if (stop_row.empty() && line.find(",force_limit_raw,") != std::string::npos) stop_row = line;
    if (line.find(",retract,") != std::string::npos) ++retract_rows;
    last_row = line;
  }
  EXPECT_GE(retract_rows, 1);
  EXPECT_NE(stop_row.find(",force_limit_raw," + format_double(r.stop_value) + ",retract,"), std::string::npos)
      << stop_row;
  EXPECT_NE(last_row.find(",force_limit_raw,"), std::string::npos);
  EXPECT_NE(last_row.find(",hold,"), std::string::npos) << last_row;
}

}  // namespace
}  // namespace hrcscan
