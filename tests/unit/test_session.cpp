// The Session over test doubles: ticks, logging, protective stops and driver faults.

#include <gtest/gtest.h>

#include <limits>
#include <sstream>

#include "controller_fixture.hpp"
#include "core/log/tick_log.hpp"
#include "core/io/input_error.hpp"
#include "core/robot/session.hpp"

namespace hrcscan {
namespace {

// A 1-D world: a perfectly tracking robot above a spring surface.
class SpringWorld final : public RobotInterface, public ForceTorqueSensor, public HapticDevice, public Clock {
 public:
  double now() override { return t_; }
  void sleep_until(double t) override {
    if (relieving_) {  // the robot's own straight-line move at its speed
      const Vec3 to_go = relief_to_.p - pose_.p;
      const double step = relief_speed_ * (t - t_);
      pose_.p += to_go.norm() <= step ? to_go : to_go.normalized() * step;
    }
    t_ = t;
  }
  bool can_relieve() const override { return can_relieve_; }
  bool relieve(const Pose& to, double speed) override {
    ++reliefs_;
    relieving_ = true;
    relief_to_ = to;
    relief_speed_ = speed;
    targets_at_relief_ = targets_;
    return true;
  }
  bool read_state(RobotState& s) override {
    if (fail_robot_at_ >= 0 && t_ >= fail_robot_at_) {
      error_ = "connection dropped";
      return false;
    }
    s.stamp_s = t_;
    s.tcp_RB = pose_;
    return true;
  }
  bool send_target(const Pose& p) override {
    pose_ = p;
    ++targets_;
    return true;
  }
  void hold() override {
    ++holds_;
    relieving_ = false;  // ends the move where it is
  }
  bool read(FtSample& f) override {
    f.stamp_s = t_;
    const double depth = std::max(0.0, surface_z_ - pose_.p.z());
    f.wrench_SS.force = Vec3(0, 0, -stiffness_ * depth);
    return true;
  }
  bool read(HapticReading& h) override {
    h.stamp_s = t_;
    return true;
  }
  const std::string& last_error() const override { return error_; }

  double t_ = 0.0, surface_z_ = 0.29, stiffness_ = 800.0, fail_robot_at_ = -1.0;
  Pose pose_ = test::start_pose();
  int targets_ = 0, holds_ = 0;
  std::string error_;
  bool can_relieve_ = false, relieving_ = false;
  int reliefs_ = 0, targets_at_relief_ = -1;
  Pose relief_to_;
  double relief_speed_ = 0.0;
};

TEST(Session, RunsTheControllerAndReachesTheDesiredForce) {
  SpringWorld world;
  ControllerConfig cfg;
  cfg.orientation.enabled = false;
  HybridController controller(cfg, Parameters{});
  SessionOptions opt;
  opt.duration_s = 60.0;
  Session session(world, world, world, world, controller, opt);
  std::stringstream log;
  TickLogWriter writer(log);
  session.set_sink(&writer);
  const SessionResult r = session.run();
  EXPECT_EQ(r.ticks, 3000);
  EXPECT_EQ(r.stop, SafetyReason::kOk);
  EXPECT_EQ(world.targets_, 3000);
  EXPECT_NEAR(-800.0 * (0.29 - world.pose_.p.z()), -5.0, 0.05);
  std::string header;
  std::getline(log, header);
  EXPECT_EQ(header.substr(0, 8), "t,px,py,");
}

TEST(Session, DriverFaultStopsWithTheReasonAndHolds) {
  SpringWorld world;
  world.fail_robot_at_ = 0.5;
  HybridController controller(ControllerConfig{}, Parameters{});
  SessionOptions opt;
  opt.duration_s = 5.0;
  Session session(world, world, world, world, controller, opt);
  const SessionResult r = session.run();
  EXPECT_EQ(r.stop, SafetyReason::kDriverFault);
  EXPECT_NE(r.reason.find("robot: connection dropped"), std::string::npos) << r.reason;
  EXPECT_EQ(r.ticks, 26);  // ticks at 0.00 .. 0.50: the faulty one is recorded, then the run ends
  EXPECT_GE(world.holds_, 1);
  EXPECT_TRUE(controller.stopped());
}

// Issue 21: a robot with its own point-to-point motion is relieved by one move to the
// retract's farthest pose at the retract speed (not by streamed targets), then held once the
// controller's retract ends (here: |F| below the release force).
TEST(Session, AForceStopInContactIsRelievedByTheRobotsOwnMoveThenHeld) {
  SpringWorld world;
  world.stiffness_ = 20000.0;
  world.can_relieve_ = true;
  ControllerConfig cfg;
  cfg.orientation.enabled = false;
  cfg.force.desired_force_n = -25.0;  // presses through the 20 N limit
  cfg.safety.max_force_n = 20.0;
  cfg.safety.on_stop_in_contact = StopInContact::kRetract;
  HybridController controller(cfg, Parameters{});
  SessionOptions opt;
  opt.duration_s = 20.0;
  Session session(world, world, world, world, controller, opt);
  const SessionResult r = session.run();
  EXPECT_NE(r.stop, SafetyReason::kOk);
  EXPECT_EQ(world.reliefs_, 1);
  EXPECT_EQ(world.targets_, world.targets_at_relief_) << "a target was streamed after the relief began";
  EXPECT_NEAR(world.relief_speed_, cfg.safety.retract_speed_m_per_s, 1e-12);
  // The farthest pose: retract_max_m back along −tool Z (tool Z points down: up in RB).
  EXPECT_GT(world.relief_to_.p.z(), world.surface_z_);
  EXPECT_GE(world.holds_, 1);
  EXPECT_FALSE(world.relieving_);
  EXPECT_EQ(r.stop_action, StopAction::kHold);
  EXPECT_LT(world.stiffness_ * std::max(0.0, world.surface_z_ - world.pose_.p.z()), 1.0);
}

// Options the loop cannot run never reach it: the constructor throws, naming the key.
TEST(Session, RefusesOptionsTheLoopCannotRun) {
  SpringWorld world;
  HybridController controller(ControllerConfig{}, Parameters{});
  const auto refusal = [&](SessionOptions opt) {
    try {
      Session session(world, world, world, world, controller, std::move(opt));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  SessionOptions opt;
  opt.period_s = 0.0;
  EXPECT_EQ(refusal(opt).rfind("Session: period_s: expected a control period > 0 s", 0), 0u) << refusal(opt);
  opt.period_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(refusal(opt).find("period_s"), std::string::npos);
  opt = SessionOptions{};
  opt.duration_s = -1.0;
  EXPECT_NE(refusal(opt).find("duration_s: expected >= 0 s"), std::string::npos) << refusal(opt);
  opt = SessionOptions{};
  opt.watchdog_periods = -1;
  EXPECT_NE(refusal(opt).find("realtime.watchdog_periods"), std::string::npos) << refusal(opt);
  opt = SessionOptions{};
  opt.max_consecutive_overruns = -2;
  EXPECT_NE(refusal(opt).find("realtime.max_consecutive_overruns"), std::string::npos) << refusal(opt);
  EXPECT_EQ(refusal(SessionOptions{}), "(accepted)");
  EXPECT_NO_THROW(SessionOptions{}.validate());
}

TEST(Session, StopFlagInterrupts) {
  SpringWorld world;
  HybridController controller(ControllerConfig{}, Parameters{});
  Session session(world, world, world, world, controller, SessionOptions{});
  std::atomic<bool> stop{true};
  const SessionResult r = session.run(&stop);
  EXPECT_TRUE(r.interrupted);
  EXPECT_EQ(r.ticks, 0);
}

}  // namespace
}  // namespace hrcscan
