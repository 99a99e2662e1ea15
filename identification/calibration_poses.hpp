#pragma once
// Where to put the tool for a load calibration: orientations that the arm can
// reach (IK within the joint limits) with the sensor held at one point, chosen
// greedily so the regressors of Eqs. (7) and (12) are as well conditioned as
// the candidates allow.

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "core/control/types.hpp"
#include "core/robot/kinematics.hpp"

namespace hrcscan::identification {

struct CalibrationPlanOptions {
  std::size_t poses = 24;  ///< orientations to choose
  /// Candidate tool axes: angle of tool Z from straight down (rad) …
  std::vector<double> tilts_rad = {0.0, 0.45, 0.9, 1.35, 1.8};
  int azimuths = 8;   ///< … at this many headings of the tilt, …
  int rolls = 4;      ///< … each turned about the tool axis this many ways.
  bool tilt = false;  ///< also condition the base-tilt regressor
};

struct CalibrationPlan {
  std::vector<Quat> orientations_RB_SS;  ///< in visiting order (nearest first from the start)
  std::vector<Eigen::VectorXd> joints;   ///< IK solution of each (rad)
  double condition_number = 0.0;         ///< 1 / the smallest column-scaled singular-value ratio
  std::size_t candidates = 0;
  std::size_t reachable = 0;
};

/// TCP pose that puts the sensor origin at `p_SS_RB` with orientation `R_RB_SS`
/// (SS has RE's axes; `tcp_in_SS` is the TCP origin in SS, m).
Pose tcp_pose_for_sensor(const Vec3& p_SS_RB, const Quat& q_RB_SS, const Vec3& tcp_in_SS);

/// Chooses orientations. Throws InputError if fewer than three candidates are reachable.
/// \param[in] chain      the arm, base RB to tip RE
/// \param[in] q_start    current joints (rad): the IK seed
/// \param[in] p_SS_RB    where the sensor origin stays (m, RB)
/// \param[in] tcp_in_SS  TCP origin in SS (m)
CalibrationPlan plan_calibration_poses(const SerialChain& chain, const Eigen::VectorXd& q_start, const Vec3& p_SS_RB,
                                       const Vec3& tcp_in_SS, const CalibrationPlanOptions& options = {});

}  // namespace hrcscan::identification
