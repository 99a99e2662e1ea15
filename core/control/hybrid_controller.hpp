#pragma once
// The paper's hybrid force/motion controller, Eqs. (38)–(41), composed of
// teleoperation (Eqs. 1–4), external force perception (17–20), friction
// compensation (25), variable-stiffness admittance on Z (32–37), classical
// admittance on X/Y (40), orientation adjustment (42–48) and the safety
// supervisor.
//
// Real-time safe: every buffer is allocated in the constructor; step() neither
// allocates, throws, locks nor does I/O. Same inputs give bit-identical outputs.

#include "core/control/classical_admittance.hpp"
#include "core/control/controller_config.hpp"
#include "core/control/controller_io.hpp"
#include "core/control/friction_compensation.hpp"
#include "core/control/ft_filter.hpp"
#include "core/control/inertia_compensation.hpp"
#include "core/control/load_compensation.hpp"
#include "core/control/orientation_adjustment.hpp"
#include "core/control/parameters.hpp"
#include "core/control/safety_supervisor.hpp"
#include "core/control/stiffness_estimator.hpp"
#include "core/control/teleoperation.hpp"
#include "core/control/variable_stiffness_admittance.hpp"

namespace hrcscan {

class HybridController {
 public:
  HybridController(const ControllerConfig& config, const Parameters& params);

  /// One control tick. `dt` is the control period (s). The first call latches
  /// the start pose (x_r of Eq. 37, the start orientation of the tilt limit).
  ControllerOutput step(const ControllerInput& in, double dt) noexcept;

  /// Latches a protective stop from outside (a driver fault); the controller
  /// holds the last measured pose from now on.
  void trigger_stop(SafetyReason reason) noexcept;
  /// The explicit reset of a latched stop: the controller restarts from the
  /// next tick's measured pose (integrators cleared, clutch released).
  void reset() noexcept;

  bool stopped() const noexcept { return safety_.stopped(); }
  SafetyReason stop_reason() const noexcept { return safety_.reason(); }
  const ControllerConfig& config() const noexcept { return config_; }
  const Parameters& parameters() const noexcept { return params_; }

 private:
  ControllerOutput hold_output() const noexcept;

  ControllerConfig config_;
  Parameters params_;
  TeleoperationMapping teleop_;
  LoadCompensator load_;
  FtFilter filter_;
  FtFilter orientation_filter_;  ///< used only with OrientationConfig::own_filter
  FrictionCompensator friction_;
  VariableStiffnessAdmittance admittance_z_;
  ClassicalAdmittance2 admittance_xy_;
  OrientationAdjuster orientation_;
  InertiaCompensator inertia_;
  StiffnessEstimator stiffness_;
  SafetySupervisor safety_;

  bool started_ = false;
  Pose base_RB_;        ///< the pose the next increment is added to (Eq. 41)
  Pose previous_tcp_RB_;
  double previous_t_ = 0.0;
  Vec3 e_xy_previous_ = Vec3::Zero();
  ControllerOutput last_;
};

}  // namespace hrcscan
