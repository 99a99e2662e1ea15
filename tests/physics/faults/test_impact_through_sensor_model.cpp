// The raw force limit behind the simulator's F/T sensor model (bias, 1 kHz
// Gaussian noise, 1/16 N quantisation): the controller is fed directly with each
// tick's mean and per-axis extremes of the model's samples — what the F/T drivers
// report — while the probe rests on a surface at −5 N behind the paper scenarios'
// 0.5 Hz filter. A 100 ms, 40 N impact stops within one tick; sensor noise alone
// never does.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/control/hybrid_controller.hpp"
#include "sim/ft_sensor_model.hpp"

namespace hrcscan {
namespace {

constexpr double kDt = 0.02;

struct Bench {
  ControllerConfig cfg;
  Parameters params;
  sim::FtSensorModel sensor{sim::FtSensorConfig{}, 4242};
  Pose pose;

  Bench() {
    cfg.ft_filter.cutoff_hz = 0.5;
    cfg.orientation.enabled = false;
    cfg.target_base = TargetBase::kCurrentPose;                      // the pose is fixed: keep the targets by it
    params.load.force_bias_SS = sim::FtSensorConfig{}.force_bias_n;  // an identified bias
    params.load.torque_bias_SS = sim::FtSensorConfig{}.torque_bias_nm;
    pose.p = Vec3(0.45, 0.0, 0.3);
    pose.q = Quat(0, 1, 0, 0);  // tool down
  }
  /// Tick k: 20 samples of the model; the true force is −5 N plus −40 N in [impact_ms, impact_ms + 100).
  ControllerInput tick(int k, long impact_ms) {
    ControllerInput in;
    in.t = in.tcp_stamp = in.ft_stamp = in.haptic_stamp = k * kDt;
    in.tcp_RB = pose;
    Vec3 lo = Vec3::Constant(1e9), hi = Vec3::Constant(-1e9);
    Wrench sum_w;
    for (int j = 0; j < 20; ++j) {
      const long ms = k * 20L + j;
      Wrench truth;
      truth.force.z() = -5.0 - (ms >= impact_ms && ms < impact_ms + 100 ? 40.0 : 0.0);
      const Wrench s = sensor.sample(truth);
      sum_w.force += s.force;
      sum_w.torque += s.torque;
      lo = lo.cwiseMin(s.force);
      hi = hi.cwiseMax(s.force);
    }
    in.ft_SS.force = sum_w.force / 20.0;
    in.ft_SS.torque = sum_w.torque / 20.0;
    in.ft_force_min_SS = lo;
    in.ft_force_max_SS = hi;
    return in;
  }
};

TEST(ImpactThroughSensorModel, StopsInTheTickTheImpactBegins) {
  for (int offset_ms : {0, 7, 19}) {  // where in the tick the impact begins
    Bench b;
    HybridController c(b.cfg, b.params);
    const long impact_ms = 200 * 20L + offset_ms;
    for (int k = 0; k < 200; ++k) ASSERT_EQ(c.step(b.tick(k, impact_ms), kDt).safety, SafetyReason::kOk) << k;
    const ControllerOutput out = c.step(b.tick(200, impact_ms), kDt);
    EXPECT_EQ(out.safety, SafetyReason::kForceLimitRaw) << offset_ms;
    EXPECT_NEAR(out.safety_value, 45.0, 0.5) << offset_ms;
    EXPECT_LT(out.external_SS.force.norm(), 20.0) << offset_ms;  // the filtered force had not
  }
}

TEST(ImpactThroughSensorModel, SensorNoiseAloneNeverStops) {
  Bench b;
  HybridController c(b.cfg, b.params);
  double peak = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const ControllerOutput out = c.step(b.tick(k, -1000000), kDt);
    ASSERT_EQ(out.safety, SafetyReason::kOk) << k;
    peak = std::max(peak, out.force_bound_n);
  }
  EXPECT_LT(peak, 6.0);  // −5 N plus a few noise standard deviations per axis
}

}  // namespace
}  // namespace hrcscan
