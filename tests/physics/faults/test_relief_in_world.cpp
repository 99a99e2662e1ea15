// Issue 11's relief figures in the simulator, end to end: sim::World (the Bullet
// arm, the belly phantom made a uniform 20 000 N/m surface) under the core
// Session with the shipped controller.yaml (safety.max_force_n 20 N) and the
// tuned gains, the robot's timing at a 20 ms and at the shipped 100 ms lookahead.
// The force stop is provoked by the force loop itself: f_d raised to −25 N, past
// the limit, so after the guarded approach's touch Eq. (37) presses on at its
// in-contact limit (0.02 m/s, 8 N per tick on this surface) through 20 N.
// Measured on the world's truth (the contact force of every 1 ms physics step,
// not the sensor):
//   retract: the true peak stays within max_force_n + 5 N and |F| < 1 N within
//            0.5 s of the stop tick, and stays so under the hold that follows;
//   hold:    the same stop leaves the probe pressing (the figure is printed).
// Each prints a row: condition | reaction | true peak | time to |F| < 1 N | left.
// The held press also measures the contact's static stiffness (F / penetration):
// the simulator resolves 20 000 N/m at its 1 ms step. HRCSCAN_RELIEF_TRACE=1 prints
// each tick (true and sensed force, measured and commanded height, stop state).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "core/config/controller_config_file.hpp"
#include "core/config/parameters_file.hpp"
#include "core/control/hybrid_controller.hpp"
#include "core/robot/session.hpp"
#include "sim/phantom_file.hpp"
#include "sim/world.hpp"

namespace hrcscan {
namespace {

constexpr double kStiffness = 20000.0;
constexpr double kGravity = 9.81;  // the simulator's
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Relief {
  SessionResult result;
  double max_force_n = 0.0;        ///< the configured limit
  double stop_t = kNaN;            ///< the stop tick's time (s)
  double cross_t = kNaN;           ///< the true force first above max_force_n (s)
  double peak_n = 0.0;             ///< the true peak of |F| over the whole run (N)
  double peak_normal_n = 0.0;      ///< ... of its normal part (N)
  double release_t = kNaN;         ///< the first physics step after the stop with |F| < 1 N (s)
  double max_after_release_n = 0;  ///< the largest true force after release_t (N)
  double left_n = 0.0;             ///< the mean true |F| over the last 0.2 s (N)
  double k_eff = kNaN;             ///< normal force / penetration over the last 0.2 s (N/m), while pressing
  int retract_ticks = 0;
  long ticks = 0;
};

Relief run_relief(double lookahead_s, StopInContact action) {
  sim::WorldConfig wc = sim::make_world_config("belly", "volunteer_a", sim::ScanMode::kHybrid, 1);
  wc.stiffness_override_n_per_m = kStiffness;
  wc.phantom.stiffness_variation = 0.0;  // a uniform 20 000 N/m, not ±20 %
  wc.start_height_m = 0.005;
  wc.timing.lookahead_s = lookahead_s;  // the rest: the shipped deploy file's timing
  sim::World world(wc);

  ControllerConfig cfg = load_controller_config(sim::shipped_data_dir() / "config" / "controller.yaml");
  cfg.force.desired_force_n = -25.0;  // past safety.max_force_n (20 N): the force loop presses through it
  cfg.safety.on_stop_in_contact = action;
  cfg.command_latency_s = wc.timing.command_latency_s();
  Parameters params = load_parameters(sim::shipped_data_dir() / "params" / "tuned.yaml");
  params.load = LoadParameters{};  // the simulator's true load and bias (a scenario's `load: truth`)
  params.load.gravity_n = world.arm().load_mass_kg() * kGravity;
  params.load.com_SS = world.arm().load_com_SS();
  params.load.force_bias_SS = wc.ft.force_bias_n;
  params.load.torque_bias_SS = wc.ft.torque_bias_nm;
  params.friction.mu_k = wc.phantom.friction_mu;
  HybridController controller(cfg, params);

  Relief r;
  r.max_force_n = cfg.safety.max_force_n;
  double tail_f = 0.0, tail_fn = 0.0, tail_pen = 0.0, tail_from = 0.0;
  long tail_n = 0;
  world.set_step_observer([&](double t, const sim::ContactState& c) {
    // |F| of the skin on the tool, normal and friction: what the stop limits (|F_e|).
    const double f = c.in_contact ? c.force_RB().norm() : 0.0;
    const double f_n = c.in_contact ? c.normal_force_n : 0.0;
    r.peak_n = std::max(r.peak_n, f);
    r.peak_normal_n = std::max(r.peak_normal_n, f_n);
    if (std::isnan(r.cross_t) && f > r.max_force_n) r.cross_t = t;
    if (!std::isnan(r.stop_t) && t > r.stop_t) {
      if (std::isnan(r.release_t) && f < 1.0)
        r.release_t = t;
      else if (!std::isnan(r.release_t))
        r.max_after_release_n = std::max(r.max_after_release_n, f);
    }
    if (tail_from > 0.0 && t > tail_from) {
      tail_f += f;
      tail_fn += f_n;
      tail_pen += c.penetration_m;
      ++tail_n;
    }
  });
  SessionOptions opt;
  opt.period_s = wc.control_period_s;
  opt.duration_s = 4.0;
  opt.end_on_stop = true;
  Session session(world, world, world, world, controller, opt);
  session.set_observer([&](const ControllerInput& in, const ControllerOutput& out) {
    if (out.safety != SafetyReason::kOk && std::isnan(r.stop_t)) r.stop_t = in.t;
    if (out.stop_action == StopAction::kRetract) ++r.retract_ticks;
    if (std::getenv("HRCSCAN_RELIEF_TRACE"))
      std::printf("t %.3f true %.2f fz %.2f fez %.2f pz %.5f cmdz %.5f brake %d safety %d action %d\n", in.t,
                  world.last_tick_truth().normal_force_n, in.ft_SS.force.z(), out.external_SS.force.z(),
                  in.tcp_RB.p.z(), out.cmd_RB.p.z(), out.brake ? 1 : 0, static_cast<int>(out.safety),
                  static_cast<int>(out.stop_action));
  });
  r.result = session.run();
  r.ticks = r.result.ticks;
  // The Session held the robot and ended: 1 s more of physics, the last 0.2 s averaged.
  const double end = world.now() + 1.0;
  tail_from = end - 0.2;
  world.sleep_until(end);
  if (tail_n > 0) {
    r.left_n = tail_f / static_cast<double>(tail_n);
    if (tail_pen > 0.0) r.k_eff = tail_fn / tail_pen;
  }
  return r;
}

void print_row(const char* condition, const Relief& r) {
  std::printf(
      "| sim %-22s | reaction %4.1f ticks | true peak %5.1f N (normal %5.1f) | |F| < 1 N %s%5.0f ms | "
      "left %5.1f N | %s |\n",
      condition, (r.stop_t - r.cross_t) / 0.02, r.peak_n, r.peak_normal_n,
      std::isnan(r.release_t) ? "never " : "after ", std::isnan(r.release_t) ? 0.0 : 1e3 * (r.release_t - r.stop_t),
      r.left_n, r.result.stop_figure.c_str());
}

class ReliefInWorld : public ::testing::TestWithParam<double> {};

TEST_P(ReliefInWorld, RetractRelievesARigidSurfaceWithinHalfASecond) {
  const double lookahead = GetParam();
  const Relief r = run_relief(lookahead, StopInContact::kRetract);
  char condition[64];
  std::snprintf(condition, sizeof condition, "lookahead %3.0f ms retract", 1e3 * lookahead);
  print_row(condition, r);
  ASSERT_FALSE(std::isnan(r.stop_t)) << "no stop";
  EXPECT_TRUE(r.result.stop == SafetyReason::kForceLimitRaw || r.result.stop == SafetyReason::kForceLimit)
      << r.result.reason;
  EXPECT_GE(r.retract_ticks, 1);
  EXPECT_EQ(r.result.stop_action, StopAction::kHold);  // relieved, then held
  EXPECT_LE(r.peak_n, r.max_force_n + 5.0);
  ASSERT_FALSE(std::isnan(r.release_t)) << "never relieved";
  EXPECT_LE(r.release_t - r.stop_t, 0.5);
  EXPECT_LT(r.max_after_release_n, 1.0);  // and the hold keeps it relieved
  EXPECT_LT(r.left_n, 1.0);
}

TEST_P(ReliefInWorld, HoldLeavesTheProbePressing) {
  const double lookahead = GetParam();
  const Relief r = run_relief(lookahead, StopInContact::kHold);
  char condition[64];
  std::snprintf(condition, sizeof condition, "lookahead %3.0f ms hold", 1e3 * lookahead);
  print_row(condition, r);
  ASSERT_FALSE(std::isnan(r.stop_t)) << "no stop";
  EXPECT_EQ(r.retract_ticks, 0);
  EXPECT_EQ(r.result.stop_action, StopAction::kHold);
  EXPECT_GT(r.left_n, 10.0);  // held where the stop happened: still pressing with most of the stop's force
  // The held press is static: its F / penetration is the contact's stiffness.
  std::printf("  held press: %.1f N, static stiffness %.0f N/m (set %.0f)\n", r.left_n, r.k_eff, kStiffness);
  EXPECT_NEAR(r.k_eff, kStiffness, 0.05 * kStiffness);
}

INSTANTIATE_TEST_SUITE_P(Lookahead, ReliefInWorld, ::testing::Values(0.02, 0.1),
                         [](const ::testing::TestParamInfo<double>& i) {
                           return std::to_string(std::lround(i.param * 1e3)) + "ms";
                         });

}  // namespace
}  // namespace hrcscan
