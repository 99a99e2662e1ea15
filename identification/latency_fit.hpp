#pragma once
// The command latency of a position-streamed arm, from what was commanded and
// what was measured (`hrcscan identify-latency`). Pure math over arrays: no
// drivers, no clock.
//
// The arm's model (Elite EC transparent transmission, core/robot/robot_timing.hpp):
// the k-th target, sent at s_k, is due at
//   due_k = max(s_k + d, due_(k−1) + t)          (t: the stream's period)
// and the arm moves linearly to it during the t before due_k (from where it
// was, from max(due_(k−1), due_k − t) on); before the first target and after
// the last it holds. `d` lumps the TT lookahead with both transports: the
// measured stamps are when a state frame reached us, not when it was sampled.
//
// Two fits over it:
//  - fit_tt_delay: the d whose model response best matches the measured
//    joints in least squares (steps and ramps alike);
//  - fit_ramp_lag: on a constant-speed ramp the model's arm is the commanded
//    ramp shifted by d; the lag of each measured sample is its stamp minus the
//    send time at which the ramp commanded its value. A model-free cross-check.

#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace hrcscan::identification {

/// Joint samples in time: row i of `q` (one column per joint, rad) at `t_s[i]` (s).
struct JointSeries {
  std::vector<double> t_s;
  Eigen::MatrixXd q;

  std::size_t size() const { return t_s.size(); }
};

/// The model arm's joints at each of `at` (s), for targets `commands` (rows at their
/// send times, increasing), period `period_s`, delay `delay_s`, holding `q_start` before the first.
Eigen::MatrixXd tt_model_response(const JointSeries& commands, const Eigen::RowVectorXd& q_start, double period_s,
                                  double delay_s, const std::vector<double>& at);

struct DelayFitOptions {
  double min_delay_s = 0.0;    ///< search range of d (s)
  double max_delay_s = 1.2;    ///< the EC accepts lookaheads up to 1 s; some room for transport
  double grid_step_s = 0.001;  ///< coarse grid, then golden-section refinement to `tolerance_s`
  double tolerance_s = 1e-5;
};

struct DelayFit {
  double delay_s = 0.0;       ///< d
  double residual_rms = 0.0;  ///< RMS of measured − model over all samples and joints (rad)
  std::size_t samples = 0;    ///< measured rows used
};

/// Least-squares d over `measured` (same columns as `commands`). Throws std::invalid_argument
/// on empty or mismatched input.
DelayFit fit_tt_delay(const JointSeries& commands, const Eigen::RowVectorXd& q_start, const JointSeries& measured,
                      double period_s, const DelayFitOptions& options = {});

/// One constant-speed ramp of one joint: the commanded values at their send
/// times (strictly monotonic in value), and the measured samples around it.
struct RampSegment {
  std::vector<double> command_t_s, command_q;
  std::vector<double> measured_t_s, measured_q;
};

struct RampLagFit {
  double lag_s = 0.0;           ///< mean lag of the measured samples behind the commanded ramp (s)
  double residual_rms_s = 0.0;  ///< RMS of the samples' lags about the mean (s)
  std::size_t samples = 0;      ///< measured samples used
};

/// The lag of the measured samples whose value lies in the middle `(1 − 2·trim)` of each
/// commanded ramp's range (the corners, where the arm leaves or joins a hold, are left out).
/// Throws std::invalid_argument if a segment is not monotonic or no sample qualifies.
RampLagFit fit_ramp_lag(const std::vector<RampSegment>& segments, double trim = 0.1);

}  // namespace hrcscan::identification
