#pragma once
// The paper's hybrid force/motion controller, Eqs. (38)–(41), composed of
// teleoperation (Eqs. 1–4), external force perception (17–20), friction
// compensation (25), variable-stiffness admittance on Z (32–37), classical
// admittance on X/Y (40), orientation adjustment (42–48), the safety
// supervisor and, after a stop in contact, the retract (StopRetract).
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
#include "core/control/stop_retract.hpp"
#include "core/control/teleoperation.hpp"
#include "core/control/variable_stiffness_admittance.hpp"

namespace hrcscan {

/// Which of its inputs still deserve trust when a stop is triggered from outside.
enum class TrustedInputs {
  kNone,          ///< hold (e.g. the robot's own driver failed)
  kPose,          ///< the pose only: a retract in contact runs blind to its full distance (F/T failed)
  kPoseAndForce,  ///< both: a retract in contact ends on the force (e.g. the haptic device failed)
};

class HybridController {
 public:
  HybridController(const ControllerConfig& config, const Parameters& params);

  /// One control tick. `dt` is the control period (s). The first call latches
  /// the start pose (x_r of Eq. 37, the start orientation of the tilt limit).
  ControllerOutput step(const ControllerInput& in, double dt) noexcept;
  /// The robot did not take this tick's target (RobotInterface::taking_targets): the next
  /// target continues from `measured_RB` (where the arm rests), not from one nobody played.
  void continue_from(const Pose& measured_RB) noexcept;

  /// Latches a protective stop from outside (a driver fault). In contact, with
  /// safety.on_stop_in_contact = retract and the pose trusted, the next steps
  /// retract (step() outputs StopAction::kRetract targets) and then hold;
  /// otherwise they hold the last measured pose (before the first good tick: the
  /// first valid measured pose). Called while already stopped, it can only take
  /// trust away (a retract turns blind or ends).
  void trigger_stop(SafetyReason reason, TrustedInputs trusted = TrustedInputs::kNone) noexcept;
  /// The explicit reset of a latched stop: the controller restarts from the
  /// next tick's measured pose (integrators cleared, clutch released).
  void reset() noexcept;

  bool stopped() const noexcept { return safety_.stopped(); }
  SafetyReason stop_reason() const noexcept { return safety_.reason(); }
  const ControllerConfig& config() const noexcept { return config_; }
  const Parameters& parameters() const noexcept { return params_; }

 private:
  /// A tick while stopped: the next retract target, or the hold pose.
  ControllerOutput stopped_step(const ControllerInput& in, double dt) noexcept;
  /// Latches `verdict` and starts the retract or the hold; returns the stop tick's output
  /// (`base` with the stop's fields). `pose_ok`/`ft_ok`: this tick's pose/F/T can be trusted.
  ControllerOutput stop(const SafetyVerdict& verdict, const ControllerInput& in, bool pose_ok, bool ft_ok, double dt,
                        ControllerOutput base) noexcept;
  void set_hold(const Pose& hold_RB) noexcept;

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
  SafetySupervisor safety_;
  StopRetract retract_;

  bool started_ = false;
  Pose base_RB_;  ///< the pose the next increment is added to (Eq. 41)
  Pose previous_tcp_RB_;
  double previous_t_ = 0.0;
  /// The sliding velocity: pose differences over time-stamp differences, held while
  /// the pose is a repeat (its stamp did not advance).
  Vec3 velocity_p_RB_ = Vec3::Zero();
  double velocity_stamp_ = 0.0;
  Vec3 v_RB_ = Vec3::Zero();
  /// In contact at the last good tick: |F| (compensated, unfiltered) ≥ release force or
  /// the orientation loop's contact state.
  bool contact_ = false;
  bool hold_known_ = false;  ///< false: stopped before any valid measured pose
  Pose hold_RB_;
  Vec3 e_xy_previous_ = Vec3::Zero();
  ControllerOutput last_;
};

}  // namespace hrcscan
