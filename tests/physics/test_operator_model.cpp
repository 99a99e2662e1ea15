// The simulated operator: strokes along TB x with the profile's amplitude,
// tremor in the 8–12 Hz band at the profile's RMS, clutch re-centring, the
// teleoperation-only height correction in the right direction, reproducible.

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

#include "core/io/input_error.hpp"
#include "sim/operator_model.hpp"
#include "sim/operator_profile.hpp"

namespace hrcscan::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(OperatorProfile, ShippedFourVolunteersDiffer) {
  std::vector<OperatorProfile> p;
  for (const char* name : {"volunteer_a", "volunteer_b", "volunteer_c", "volunteer_d"})
    p.push_back(load_shipped_operator(name));
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      EXPECT_NE(p[i].stroke_period_s, p[j].stroke_period_s);
      EXPECT_NE(p[i].tremor_rms_m, p[j].tremor_rms_m);
      EXPECT_NE(p[i].reaction_time_s, p[j].reaction_time_s);
    }
  EXPECT_THROW(load_shipped_operator("volunteer_z"), InputError);
}

TEST(OperatorProfile, LoaderNamesTheKey) {
  const std::string good =
      "name: x\nstrokes: {amplitude_m: 0.01, period_s: 5}\ntremor: {rms_m: 0.0002, frequency_hz: 9}\n"
      "reaction: {reaction_time_s: 0.2}\n";
  EXPECT_NO_THROW(parse_operator_profile(good, "o.yaml"));
  std::string bad = good;
  bad.replace(bad.find("frequency_hz: 9"), 15, "frequency_hz: 20");
  try {
    parse_operator_profile(bad, "o.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tremor.frequency_hz"), std::string::npos) << e.what();
  }
}

TEST(OperatorModel, StrokesTremorAndClutch) {
  OperatorProfile p = load_shipped_operator("volunteer_a");
  p.speed_variation = 0.0;
  OperatorModel op(p, ScanMode::kHybrid, TeleoperationConfig{}, 1.0, 0.001, 5);
  const double dt = 0.002;
  std::vector<double> x, y;
  double x_min = 1, x_max = -1;
  bool released = false, re_pressed = false;
  for (int k = 0; k <= 60000; ++k) {  // 120 s
    const double t = k * dt;
    const HapticSample s = op.sample(t);
    if (t > 1.5 && t < 21.5) {
      x.push_back(s.p_TB.x());
      y.push_back(s.p_TB.y());
      x_min = std::min(x_min, s.p_TB.x());
      x_max = std::max(x_max, s.p_TB.x());
    }
    if (t > 1.0 && !s.button) released = true;
    if (released && s.button) re_pressed = true;
  }
  // Stroke amplitude (plus sub-millimetre tremor).
  EXPECT_NEAR(0.5 * (x_max - x_min), p.stroke_amplitude_m, 0.0008);
  // The hand rests on y (hybrid mode): y is tremor only; its RMS and band.
  double ss = 0;
  for (double v : y) ss += v * v;
  EXPECT_NEAR(std::sqrt(ss / y.size()), p.tremor_rms_m, 0.3 * p.tremor_rms_m);
  // Power spectrum of y: the peak lies in 8–12 Hz.
  double best_f = 0, best_p = 0;
  for (double f = 1.0; f <= 20.0; f += 0.1) {
    std::complex<double> acc = 0;
    for (std::size_t i = 0; i < y.size(); ++i) acc += y[i] * std::polar(1.0, -2 * kPi * f * i * dt);
    if (std::norm(acc) > best_p) {
      best_p = std::norm(acc);
      best_f = f;
    }
  }
  EXPECT_GE(best_f, 8.0);
  EXPECT_LE(best_f, 12.0);
  EXPECT_TRUE(released) << "the clutch was never released to re-centre";
  EXPECT_TRUE(re_pressed);
}

TEST(OperatorModel, SameSeedSameHand) {
  const OperatorProfile p = load_shipped_operator("volunteer_b");
  OperatorModel a(p, ScanMode::kHybrid, TeleoperationConfig{}, 0.5, 0.001, 8);
  OperatorModel b(p, ScanMode::kHybrid, TeleoperationConfig{}, 0.5, 0.001, 8);
  OperatorModel c(p, ScanMode::kHybrid, TeleoperationConfig{}, 0.5, 0.001, 9);
  bool differs = false;
  for (int k = 0; k < 500; ++k) {
    const HapticSample sa = a.sample(k * 0.02), sb = b.sample(k * 0.02), sc = c.sample(k * 0.02);
    EXPECT_EQ(sa.p_TB, sb.p_TB);
    EXPECT_EQ(sa.button, sb.button);
    differs = differs || sa.p_TB != sc.p_TB;
  }
  EXPECT_TRUE(differs);
}

TEST(OperatorModel, TeleoperationCorrectsHeightAndTiltBySight) {
  OperatorProfile p = load_shipped_operator("volunteer_a");
  p.sight_height_noise_m = 0.0;
  p.sight_angle_noise_rad = 0.0;
  p.tremor_rms_m = 0.0;
  const TeleoperationConfig map;
  OperatorModel op(p, ScanMode::kTeleoperation, map, 100.0, 0.001, 1);
  OperatorObservation above;
  above.gap_m = 0.02;                                                        // 2 cm above the skin
  above.tool_z_RB = Eigen::AngleAxisd(0.2, Vec3::UnitX()) * Vec3(0, 0, -1);  // tilted 0.2 rad
  above.normal_RB = Vec3::UnitZ();
  op.sample(0.0);
  for (int k = 0; k < 1000; ++k) op.observe(above);
  const HapticSample s0 = op.sample(0.6);
  for (int k = 0; k < 200; ++k) op.observe(above);
  const HapticSample s1 = op.sample(0.8);
  ASSERT_TRUE(s0.button && s1.button);
  // The robot displacement implied by the hand's motion (Eq. 2) goes down.
  const Vec3 d_RB = map.R_RB_TB * map.scale.cwiseProduct(s1.p_TB - s0.p_TB);
  EXPECT_LT(d_RB.z(), -1e-4);
  // The stylus turn, carried into RB (Eq. 4), turns the tool axis towards −n.
  const Mat3 dR_TB = (s1.q_TB_TT * s0.q_TB_TT.inverse()).toRotationMatrix();
  const Mat3 dR_RB = map.R_RB_TB * dR_TB * map.R_RB_TB.transpose();
  const Vec3 z_after = dR_RB * above.tool_z_RB;
  EXPECT_LT(std::acos(std::clamp(z_after.dot(-above.normal_RB), -1.0, 1.0)), 0.2 - 1e-4);
}

}  // namespace
}  // namespace hrcscan::sim
