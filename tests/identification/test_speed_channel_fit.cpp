// The speed-channel fit (identification/speed_channel_fit.hpp) on the model's own data: it
// recovers the delay and the acceleration limit, and an acceleration at the commanded one is
// flagged as such (the arm's limit is not observable below it).

#include <gtest/gtest.h>

#include <algorithm>

#include "identification/speed_channel_fit.hpp"

namespace hrcscan::identification {
namespace {

SpeedSteps steps(double acc) {
  SpeedSteps s;
  s.acc_m_s2 = acc;
  s.hold_s = 0.06;
  double t = 0.0;
  for (const double v : {0.0, 0.02, 0.0, -0.02, 0.0})
    for (int i = 0; i < 20; ++i, t += 0.02) s.sent_s.push_back(t), s.v_m_s.push_back(v);
  return s;
}

PositionSeries measured(const SpeedSteps& s, double d, double a) {
  PositionSeries m;
  for (double t = 0.001; t < 2.2; t += 0.008) m.t_s.push_back(t);
  m.x_m = speed_model_positions(s, d, a, 0.3, m.t_s);
  return m;
}

TEST(SpeedChannelFit, RecoversDelayAndAccelerationLimit) {
  const SpeedSteps s = steps(5.0);
  const SpeedFit fit = fit_speed_channel(s, measured(s, 0.045, 0.5));
  EXPECT_NEAR(fit.delay_s, 0.045, 1e-4);
  EXPECT_NEAR(fit.acc_m_s2, 0.5, 0.005);
  EXPECT_FALSE(fit.acc_at_command);
  EXPECT_LT(fit.residual_rms_m, 1e-6);
  // The model moved: +20 mm/s for 0.4 s is 8 mm up, then back.
  const PositionSeries m = measured(s, 0.045, 0.5);
  EXPECT_NEAR(*std::max_element(m.x_m.begin(), m.x_m.end()) - 0.3, 0.008, 0.001);
  EXPECT_NEAR(m.x_m.back(), 0.3, 1e-9);
}

TEST(SpeedChannelFit, AnAccelerationAtTheCommandedOneIsFlagged) {
  const SpeedSteps s = steps(0.4);
  const SpeedFit fit = fit_speed_channel(s, measured(s, 0.02, 3.0));  // the arm could do more
  EXPECT_NEAR(fit.delay_s, 0.02, 1e-4);
  EXPECT_TRUE(fit.acc_at_command);
  EXPECT_THROW(fit_speed_channel(SpeedSteps{}, measured(s, 0.02, 3.0)), std::invalid_argument);
}

}  // namespace
}  // namespace hrcscan::identification
