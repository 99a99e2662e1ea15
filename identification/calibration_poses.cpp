#include "identification/calibration_poses.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/io/input_error.hpp"
#include "identification/observability.hpp"

namespace hrcscan::identification {
namespace {

double score(const ObservabilityReport& r, bool tilt) {
  return std::min({r.com_ratio, r.gravity_ratio, tilt ? r.tilt_ratio : 1.0});
}

}  // namespace

Pose tcp_pose_for_sensor(const Vec3& p_SS_RB, const Quat& q_RB_SS, const Vec3& tcp_in_SS) {
  return {p_SS_RB + q_RB_SS * tcp_in_SS, q_RB_SS};
}

CalibrationPlan plan_calibration_poses(const SerialChain& chain, const Eigen::VectorXd& q_start, const Vec3& p_SS_RB,
                                       const Vec3& tcp_in_SS, const CalibrationPlanOptions& options) {
  // Tool straight down with tool X along RB x: R = diag(1, −1, −1).
  const Quat down(Mat3(Vec3(1, -1, -1).asDiagonal()));
  std::vector<Quat> cand;
  std::vector<Eigen::VectorXd> cand_q;
  CalibrationPlan plan;
  ChainWorkspace ws(chain);
  Eigen::VectorXd q(chain.dof());
  for (double tilt : options.tilts_rad) {
    const int headings = tilt == 0.0 ? 1 : options.azimuths;
    for (int a = 0; a < headings; ++a) {
      const double az = 2.0 * std::numbers::pi * a / headings;
      const Vec3 axis(std::cos(az), std::sin(az), 0.0);  // tilt about a horizontal RB axis
      for (int r = 0; r < options.rolls; ++r) {
        const double roll = 2.0 * std::numbers::pi * r / options.rolls;
        const Quat o = Quat(Eigen::AngleAxisd(tilt, axis)) * down * Quat(Eigen::AngleAxisd(roll, Vec3::UnitZ()));
        ++plan.candidates;
        if (!chain.ik(ws, tcp_pose_for_sensor(p_SS_RB, o, tcp_in_SS), q_start, q)) continue;
        cand.push_back(o.normalized());
        cand_q.push_back(q);
      }
    }
  }
  plan.reachable = cand.size();
  if (cand.size() < 3)
    throw InputError("collect-calibration", "only " + std::to_string(cand.size()) + " of " +
                                                std::to_string(plan.candidates) +
                                                " candidate orientations are reachable from this position");

  // Greedy: add the candidate that most raises the worst singular-value ratio;
  // while that is still zero (fewer than three), the one farthest from those chosen.
  std::vector<std::size_t> chosen;
  std::vector<bool> used(cand.size(), false);
  std::vector<Quat> set;
  const std::size_t n = std::min(options.poses, cand.size());
  while (chosen.size() < n) {
    std::size_t best = 0;
    double best_score = -1.0;
    double best_spread = -1.0;
    for (std::size_t i = 0; i < cand.size(); ++i) {
      if (used[i]) continue;
      set.push_back(cand[i]);
      const double s = score(orientation_conditioning(set, options.tilt), options.tilt);
      set.pop_back();
      double spread = std::numeric_limits<double>::infinity();
      for (const auto& c : set) spread = std::min(spread, c.angularDistance(cand[i]));
      if (s > best_score + 1e-12 || (std::abs(s - best_score) <= 1e-12 && spread > best_spread)) {
        best = i;
        best_score = s;
        best_spread = spread;
      }
    }
    used[best] = true;
    chosen.push_back(best);
    set.push_back(cand[best]);
  }
  plan.condition_number = 1.0 / std::max(score(orientation_conditioning(set, options.tilt), options.tilt), 1e-300);

  // Visit nearest-first, in joint space, from the start.
  Eigen::VectorXd at = q_start;
  std::vector<bool> done(chosen.size(), false);
  for (std::size_t k = 0; k < chosen.size(); ++k) {
    std::size_t next = 0;
    double dist = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < chosen.size(); ++j) {
      if (done[j]) continue;
      const double d = (cand_q[chosen[j]] - at).cwiseAbs().maxCoeff();
      if (d < dist) {
        dist = d;
        next = j;
      }
    }
    done[next] = true;
    at = cand_q[chosen[next]];
    plan.orientations_RB_SS.push_back(cand[chosen[next]]);
    plan.joints.push_back(at);
  }
  return plan;
}

}  // namespace hrcscan::identification
