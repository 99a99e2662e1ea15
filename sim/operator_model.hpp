#pragma once
// The simulated Touch X and the hand on it. In the paper's HRC experiment the
// operator slides the stylus back and forth in the XZ plane of TB (Sec. 6;
// TB x, z map to RE y, −x by Eq. (50)), holding the clutch, re-centring the
// stylus with the clutch released when the hand has drifted; the robot does Z
// and the orientation. In the teleoperation-only baseline he must also keep the
// contact himself (Eqs. (2), (4)): from delayed, noisy sight of the probe he
// corrects the height and the tilt proportionally — which is why the force then
// varies far more.
//
// Deterministic for a seed; allocates only in the constructor.

#include <cstdint>
#include <random>
#include <vector>

#include "core/control/controller_config.hpp"
#include "core/control/types.hpp"
#include "sim/operator_profile.hpp"

namespace hrcscan::sim {

/// Who keeps the contact: the robot (the paper's HRC method) or the operator.
enum class ScanMode { kHybrid, kTeleoperation };

/// What the operator sees of the probe, in RB (the simulator's truth).
struct OperatorObservation {
  double gap_m = 0.0;               ///< tip height above the skin along its normal (< 0: pressed in)
  Vec3 tool_z_RB = -Vec3::UnitZ();  ///< the probe's axis (RE z)
  Vec3 normal_RB = Vec3::UnitZ();   ///< the skin's outward normal under the probe
};

class OperatorModel {
 public:
  /// \param[in] profile          the volunteer
  /// \param[in] mode             who keeps the contact
  /// \param[in] teleop           the master-to-robot mapping (R_RB_TB, S) the controller uses
  /// \param[in] stroke_start_s   strokes begin at this time (the hand is still before)
  /// \param[in] observation_dt_s period of observe() calls (the physics step)
  /// \param[in] seed             tremor phases, speed variation, sight noise
  OperatorModel(const OperatorProfile& profile, ScanMode mode, const TeleoperationConfig& teleop, double stroke_start_s,
                double observation_dt_s, std::uint64_t seed);

  /// Records what is visible now; call once per physics step (teleoperation only uses it).
  void observe(const OperatorObservation& obs);
  /// The device reading at time t (s; non-decreasing between calls).
  HapticSample sample(double t);

  bool clutch_held() const { return phase_ == Phase::kEngaged; }
  const OperatorProfile& profile() const { return profile_; }

 private:
  enum class Phase { kWaitStart, kEngaged, kRecentring, kWaitPress };
  void advance(double t);
  const OperatorObservation& delayed() const;
  double ou_step(double x, double tau_s, double dt);

  OperatorProfile profile_;
  ScanMode mode_;
  TeleoperationConfig teleop_;
  double stroke_start_s_;
  double obs_dt_s_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> n01_{0.0, 1.0};

  // Tremor: three sinusoids per axis.
  std::array<std::array<double, 3>, 3> tremor_freq_{}, tremor_phase_{}, tremor_amp_{};

  double t_ = 0.0;
  Phase phase_ = Phase::kWaitStart;
  double phase_until_ = 0.0;
  double stroke_phase_ = 0.0;  ///< φ of x = A·sin φ
  double speed_noise_ = 0.0;   ///< unit-variance slow noise of the stroke speed
  double progress_dir_ = 1.0;
  double travel_ = 0.0;          ///< device-side progress since the last turn
  Vec3 hand_TB_ = Vec3::Zero();  ///< the hand's intended tip position (no tremor)
  Vec3 recentre_from_ = Vec3::Zero();
  Vec3 centre_TB_ = Vec3::Zero();
  double height_offset_TB_ = 0.0;  ///< accumulated height corrections (teleoperation)
  Quat stylus_ = Quat::Identity();
  double sight_height_noise_ = 0.0;
  Eigen::Vector2d sight_angle_noise_ = Eigen::Vector2d::Zero();

  std::vector<OperatorObservation> ring_;
  std::size_t ring_count_ = 0;
};

}  // namespace hrcscan::sim
