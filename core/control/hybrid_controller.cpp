#include "core/control/hybrid_controller.hpp"

namespace hrcscan {

HybridController::HybridController(const ControllerConfig& config, const Parameters& params)
    : config_(config),
      params_(params),
      teleop_(config.teleoperation),
      load_(params.load),
      filter_(config.ft_filter),
      orientation_filter_(config.orientation.filter),
      friction_(config.friction, params.friction.mu_k),
      admittance_z_(params.gains, config.force),
      admittance_xy_(config.xy_admittance),
      orientation_(config.orientation),
      inertia_(config.inertia, params.load, config.period_s),
      stiffness_(config.force.stiffness_estimation),
      safety_(config.safety) {
  last_.desired_force_n = config.force.desired_force_n;
}

void HybridController::trigger_stop(SafetyReason reason) noexcept {
  safety_.latch(reason, started_ ? previous_tcp_RB_ : last_.cmd_RB);
}

void HybridController::reset() noexcept {
  safety_.reset();
  started_ = false;
  teleop_.reset();
  filter_.reset();
  orientation_filter_.reset();
  admittance_z_.reset();
  admittance_xy_.reset();
  orientation_.reset();
  e_xy_previous_.setZero();
  inertia_.reset();
  stiffness_.reset();
}

ControllerOutput HybridController::hold_output() const noexcept {
  ControllerOutput out = last_;
  out.cmd_RB = safety_.hold_pose();
  out.safety = safety_.reason();
  out.brake = false;
  return out;
}

ControllerOutput HybridController::step(const ControllerInput& in, double dt) noexcept {
  if (safety_.stopped()) return hold_output();

  const bool first = !started_;
  if (const SafetyReason r = safety_.check_inputs(in, previous_t_, first); r != SafetyReason::kOk) {
    // Hold the last pose known to be good (the measured one may be the bad input).
    const bool pose_ok = r != SafetyReason::kPoseInvalid && r != SafetyReason::kTimeNotIncreasing;
    safety_.latch(r, pose_ok ? in.tcp_RB : (started_ ? previous_tcp_RB_ : last_.cmd_RB));
    return hold_output();
  }
  if (first) {
    started_ = true;
    base_RB_ = in.tcp_RB;
    base_RB_.q.normalize();
    previous_tcp_RB_ = base_RB_;
    safety_.start(base_RB_);
    last_.cmd_RB = base_RB_;
  }

  const Mat3 R_RB_SS = in.tcp_RB.q.normalized().toRotationMatrix();  // SS is aligned with RE

  // External force perception, Eqs. (17)–(20).
  Wrench compensated = load_.compensate(in.ft_SS, R_RB_SS);
  // Friction compensation, Eq. (25), with the tool velocity in RE over the same tick
  // as the (tick-mean) reading. It comes before the filter so that the friction
  // estimate and the force it is removed from belong to the same instant: after a
  // low-pass filter the force lags the velocity and every stroke reversal would
  // subtract friction of the wrong sign.
  const Vec3 v_RE = first ? Vec3::Zero() : Vec3(R_RB_SS.transpose() * (in.tcp_RB.p - previous_tcp_RB_.p) / dt);
  // The load's inertia (optional, not in the paper; zero when off): the reading had −m·a.
  compensated.force += inertia_.force_SS(R_RB_SS);
  compensated.force = friction_.compensate(compensated.force, v_RE);
  // The F/T filter (Sec. 3.2: F_e is the force after filtering and compensation).
  const Wrench filtered = filter_.step(compensated, dt);
  const Vec3 F_e = filtered.force;
  // The force whose direction the tool follows (Eq. 43): F_e, or the same
  // compensated force through the orientation loop's own filter.
  const Vec3 F_dir = config_.orientation.own_filter ? orientation_filter_.step(compensated, dt).force : F_e;

  ControllerOutput out;
  out.external_SS.force = F_e;
  out.external_SS.torque = filtered.torque;
  out.desired_force_n = admittance_z_.desired_force();
  previous_tcp_RB_ = in.tcp_RB;
  previous_t_ = in.t;

  if (const SafetyReason r = safety_.check_force(F_e); r != SafetyReason::kOk) {
    safety_.latch(r, in.tcp_RB);
    last_ = out;
    return hold_output();
  }

  Pose base = config_.target_base == TargetBase::kCurrentPose ? in.tcp_RB : base_RB_;
  const Mat3 R_RB_RE = base.q.normalized().toRotationMatrix();
  teleop_.update(in.haptic, base.q);
  // V_tar is taken in SS as measured and the turn applied to the base (Eq. 48):
  // the measured pose never enters the orientation loop. Carrying V_tar into the
  // base frame with the measured R_RB_SS would take the robot's lag out of the
  // loop, but a pose one tick staler than the force (a monitor frame that has
  // not arrived yet) then reads as a turn of the surface: positive feedback that
  // tilted a deploy run by 45°. The robot's lag instead acts as one tick of delay,
  // which the loop gain (< 1) tolerates.
  const Mat3 R_RE_RE2 = orientation_.step(F_dir);
  out.in_contact = orientation_.in_contact();

  Pose target;
  if (config_.mode == ControlMode::kHybrid) {
    // Eq. (40): ΔX_RE = (R_RE_TB·S·ΔX_TB + e)·λ' + ẋ_c·Δt·λ   (e enters as its change this tick)
    const Eigen::Vector2d e_xy = admittance_xy_.step(F_e.head<2>(), dt);
    // The surface stiffness along the tool axis from the measured motion and the
    // compensated (unfiltered) force, scheduling b (ForceGains::reference_stiffness_n_per_m).
    const double pressing = admittance_z_.desired_force() < 0.0 ? -compensated.force.z() : compensated.force.z();
    const double s_tool = (R_RB_SS.col(2)).dot(in.tcp_RB.p);
    admittance_z_.schedule(stiffness_.update(pressing, s_tool, admittance_z_.in_contact()));
    out.stiffness_estimate_n_per_m = stiffness_.estimate();
    const double xdot_c = admittance_z_.step(F_e.z(), dt, compensated.force.z());
    if (admittance_z_.touched()) {
      // First touch from the guarded approach: the robot discards its queued
      // approach (Session → RobotInterface::brake) and this target continues from
      // where the arm is, not from the approach it will not finish.
      out.brake = true;
      base.p = in.tcp_RB.p;
    }
    const Vec3 tele_RE = teleop_.delta_RE();
    Vec3 dX_RE;
    dX_RE.x() = tele_RE.x() + (e_xy.x() - e_xy_previous_.x());
    dX_RE.y() = tele_RE.y() + (e_xy.y() - e_xy_previous_.y());
    dX_RE.z() = xdot_c * dt;
    e_xy_previous_.head<2>() = e_xy;
    // Eq. (41): X_tar = X_cur + R_RB_RE · ΔX_RE
    target.p = base.p + R_RB_RE * dX_RE;
    // Eq. (48): R_RB_RE' = R_RB_RE · R_RE_RE'
    target.q = Quat(R_RB_RE * R_RE_RE2).normalized();
    out.stiffness_kv = admittance_z_.stiffness();
  } else {
    // Teleoperation only: Eq. (2) for position, Eq. (4) for orientation while engaged.
    target.p = base.p + teleop_.delta_RB();
    target.q = teleop_.engaged() ? teleop_.orientation_RB() : base.q.normalized();
  }

  // After a brake the arm is where it was measured, not at the last command.
  if (const SafetyReason r = safety_.check_target(target, out.brake ? in.tcp_RB : last_.cmd_RB);
      r != SafetyReason::kOk) {
    safety_.latch(r, in.tcp_RB);
    last_ = out;  // its cmd_RB is never sent: hold_output() sends the hold pose
    return hold_output();
  }
  out.cmd_RB = target;
  out.safety = SafetyReason::kOk;
  base_RB_ = target;
  inertia_.push_target(target);
  last_ = out;
  return out;
}

}  // namespace hrcscan
