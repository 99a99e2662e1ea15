#pragma once
// The speed channel's delay and acceleration limit from small speed steps in free space
// (`hrcscan identify-latency --channel speed`). Pure math over arrays: no drivers, no clock.
//
// The model is core/robot/speed_channel.hpp along one axis: command k (speed v_k, m/s) sent at
// s_k takes effect at s_k + d and is reached at min(acc_cmd, a) m/s², held `hold_s` after it
// takes effect. The measured positions (m, along the same axis, at the monitor frames' stamps)
// are compared with the model's from the first sample on, in least squares over (d, a): a grid
// over d, for each a golden-section search on log a, then d refined the same way.

#include <cstddef>
#include <vector>

namespace hrcscan::identification {

struct SpeedSteps {
  std::vector<double> sent_s;  ///< send times (s), increasing
  std::vector<double> v_m_s;   ///< the commanded speed along the axis (m/s)
  double acc_m_s2 = 1.0;       ///< the commands' acc (m/s²): the fitted limit is at most this
  double hold_s = 0.06;        ///< the commands' t (s)
};

struct PositionSeries {
  std::vector<double> t_s;  ///< stamps (s), increasing
  std::vector<double> x_m;  ///< position along the axis (m)
};

struct SpeedFitOptions {
  double min_delay_s = 0.0, max_delay_s = 0.5;
  double delay_grid_s = 0.001;
  double min_acc_m_s2 = 0.01;
};

struct SpeedFit {
  double delay_s = 0.0;
  double acc_m_s2 = 0.0;        ///< the fitted acceleration (≤ the commanded)
  bool acc_at_command = false;  ///< within 2 % of the commanded acc: the limit is not below it
  double residual_rms_m = 0.0;
  std::size_t samples = 0;
};

/// The model's positions at each of `at` (s) from x(at[0]) = x0.
std::vector<double> speed_model_positions(const SpeedSteps& steps, double delay_s, double acc_m_s2, double x0,
                                          const std::vector<double>& at);

/// Least-squares (d, a). Throws std::invalid_argument on empty or mismatched input.
SpeedFit fit_speed_channel(const SpeedSteps& steps, const PositionSeries& measured,
                           const SpeedFitOptions& options = {});

}  // namespace hrcscan::identification
