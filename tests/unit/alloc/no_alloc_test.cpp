// Proves that HybridController::step() allocates nothing: the global operator
// new is replaced by a counting one for this binary only.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "core/control/hybrid_controller.hpp"

#include "tests/lib/counting_operator_new.hpp"

namespace {
std::atomic<long>& g_allocations = hrcscan::testing_support::g_operator_new_calls;
}

namespace hrcscan {
namespace {

void run_ticks(HybridController& c, ControlMode mode, int n) {
  ControllerInput in;
  in.tcp_RB.p = Vec3(0.45, 0, 0.3);
  in.tcp_RB.q = Quat(0, 1, 0, 0);
  in.haptic.button = true;
  for (int k = 0; k < n; ++k) {
    const double t = k * 0.02;
    in.t = in.tcp_stamp = in.ft_stamp = in.haptic_stamp = t;
    in.haptic.p_TB = Vec3(0.01 * std::sin(t), 0, 0);
    in.haptic.q_TB_TT = Quat(Eigen::AngleAxisd(0.001 * k * (mode == ControlMode::kTeleoperation), Vec3::UnitX()));
    in.ft_SS.force = Vec3(0.5 * std::sin(3 * t), 0.2, k > 50 ? -5.0 + std::cos(t) : 0.0);
    const ControllerOutput out = c.step(in, 0.02);
    in.tcp_RB = out.cmd_RB;
  }
}

TEST(RealTime, StepAllocatesNothingInEveryMode) {
  for (ControlMode mode : {ControlMode::kHybrid, ControlMode::kTeleoperation}) {
    for (FtFilterType filter : {FtFilterType::kNone, FtFilterType::kLowPass, FtFilterType::kMovingMean}) {
      ControllerConfig cfg;
      cfg.mode = mode;
      cfg.ft_filter.type = filter;
      cfg.orientation.own_filter = true;  // the orientation loop's own filter, of every type too
      cfg.orientation.filter.type = filter;
      cfg.orientation.gain = 0.5;
      cfg.inertia.enabled = true;
      Parameters params;
      params.load.gravity_n = 4.9;
      HybridController c(cfg, params);  // allocation is allowed here
      const long before = g_allocations.load();
      run_ticks(c, mode, 500);
      c.trigger_stop(SafetyReason::kDriverFault);  // and in the stopped path
      run_ticks(c, mode, 10);
      EXPECT_EQ(g_allocations.load() - before, 0)
          << "mode " << static_cast<int>(mode) << " filter " << static_cast<int>(filter);
    }
  }
}

// The stop path that keeps producing targets: a force stop in contact, the retract
// along −tool Z until the (spring) contact force is gone, then the hold.
TEST(RealTime, RetractAfterAForceStopAllocatesNothing) {
  for (bool blind : {false, true}) {
    ControllerConfig cfg;
    cfg.mode = ControlMode::kTeleoperation;  // the probe rests; the surface comes up to it
    cfg.ft_filter.cutoff_hz = 0.5;
    HybridController c(cfg, Parameters{});
    ControllerInput in;
    in.tcp_RB.p = Vec3(0.45, 0, 0.3);
    in.tcp_RB.q = Quat(0, 1, 0, 0);
    const double k_e = 20000.0;
    const long before = g_allocations.load();
    int retract_ticks = 0, hold_ticks = 0;
    for (int k = 0; k < 400; ++k) {
      in.t = in.tcp_stamp = in.ft_stamp = in.haptic_stamp = k * 0.02;
      const double surface_z = 0.29 + 0.0002 * k;  // rising at 10 mm/s into the tool
      const double fz = -k_e * std::max(0.0, surface_z - in.tcp_RB.p.z());
      in.ft_SS.force = Vec3(0, 0, fz);
      in.ft_force_min_SS = Vec3(0, 0, fz - 0.5);
      in.ft_force_max_SS = Vec3(0, 0, fz + 0.5);
      if (blind && c.stopped()) in.ft_SS.force.x() = std::nan("");  // the reading breaks: blind
      const ControllerOutput out = c.step(in, 0.02);
      retract_ticks += out.stop_action == StopAction::kRetract;
      hold_ticks += out.stop_action == StopAction::kHold;
      if (out.stop_action != StopAction::kHold) in.tcp_RB = out.cmd_RB;
    }
    EXPECT_EQ(g_allocations.load() - before, 0) << "blind " << blind;
    EXPECT_TRUE(c.stopped());
    EXPECT_GT(retract_ticks, 0);
    EXPECT_GT(hold_ticks, 0);
  }
}

TEST(RealTime, TheCounterCounts) {
  const long before = g_allocations.load();
  void* p = ::operator new(16);  // a direct call: not elidable, unlike a new-expression
  ::operator delete(p);
  EXPECT_EQ(g_allocations.load() - before, 1);
}

}  // namespace
}  // namespace hrcscan
