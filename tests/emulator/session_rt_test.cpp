// The real-time Session with the real drivers against the emulators, in this
// process: a control thread stuck in a tick is caught by the watchdog, which
// sends the Elite `stop` from its own thread while the control thread is still
// stuck; a stall is skipped, not made up with a burst of targets.

#include <gtest/gtest.h>

#include <algorithm>

#include "tests/emulator/in_process_deploy.hpp"

namespace hrcscan::emulator {
namespace {

using namespace testing;

TEST(SessionRealtimeEmulators, TheWatchdogStopsTheEliteWhileTheControlThreadIsStuck) {
  DeployRig rig("watchdog");
  InProcessDeploy d(rig.write_config());
  StallingRobot robot(d.devices->robot(), 30, 1.0);
  SessionOptions opt;
  opt.period_s = d.cfg.period_s;
  opt.duration_s = 5.0;
  opt.watchdog_periods = 3;
  opt.max_consecutive_overruns = 0;
  Session session(robot, d.devices->ft(), *d.haptic, d.devices->clock(), *d.controller, opt);
  const SessionResult r = session.run();
  EXPECT_EQ(r.stop, SafetyReason::kWatchdog) << r.reason;
  EXPECT_TRUE(r.watchdog_fired);
  // `stop` reached the controller during the stall, i.e. from the watchdog's thread.
  const auto stopped = rig.ec().last_call_time("stop");
  ASSERT_TRUE(stopped.has_value());
  EXPECT_GT(*stopped, robot.stall_start);
  EXPECT_LT(*stopped, robot.stall_end);
  EXPECT_FALSE(rig.ec().tt_active());
  const auto times = rig.ec().tt_target_times();
  EXPECT_EQ(std::count_if(times.begin(), times.end(), [&](auto t) { return t > *stopped; }), 0);
}

TEST(SessionRealtimeEmulators, AStallIsSkippedNotBursted) {
  DeployRig rig("skip");
  InProcessDeploy d(rig.write_config());
  StallingRobot robot(d.devices->robot(), 30, 0.1);  // five periods stuck in one tick
  SessionOptions opt;
  opt.period_s = d.cfg.period_s;
  opt.duration_s = 2.0;
  opt.watchdog_periods = 20;  // this test is about the skip
  Session session(robot, d.devices->ft(), *d.haptic, d.devices->clock(), *d.controller, opt);
  const SessionResult r = session.run();
  EXPECT_EQ(r.stop, SafetyReason::kOk) << r.reason;
  EXPECT_GE(r.overrun_ticks, 1);
  EXPECT_GE(r.skipped_ticks, 4);
  EXPECT_EQ(r.ticks + r.skipped_ticks, 100);
  // One target per tick run: the skipped deadlines sent nothing.
  EXPECT_EQ(static_cast<long>(rig.ec().tt_targets_deg().size()), r.ticks);
}

}  // namespace
}  // namespace hrcscan::emulator
