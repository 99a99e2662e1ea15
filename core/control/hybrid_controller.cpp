#include "core/control/hybrid_controller.hpp"

#include <cmath>
#include <limits>

#include "core/control/latency_schedule.hpp"

namespace hrcscan {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool pose_valid(const Pose& p) {
  return p.p.allFinite() && p.q.coeffs().allFinite() && std::abs(p.q.norm() - 1.0) < 1e-3;
}

Pose nan_pose() {
  Pose p;
  p.p.setConstant(kNaN);
  p.q.coeffs().setConstant(kNaN);
  return p;
}

// The Z admittance for the robot's latency: the part beyond the reference compensated, the
// gains scheduled for the rest (latency_schedule.hpp).
VariableStiffnessAdmittance force_loop(const ControllerConfig& c, const ForceGains& gains) {
  const ForceLatencyPlan plan = force_latency_plan(gains, c.force, c.command_latency_s, c.period_s);
  return VariableStiffnessAdmittance(gains_for_latency(gains, plan.gains_latency_s, c.period_s), c.force,
                                     plan.reference_ticks, plan.extra_ticks, c.ft_filter);
}

bool force_stop(SafetyReason r) { return r == SafetyReason::kForceLimit || r == SafetyReason::kForceLimitRaw; }

}  // namespace

HybridController::HybridController(const ControllerConfig& config, const Parameters& params)
    : config_(config),
      params_(params),
      teleop_(config.teleoperation),
      load_(params.load),
      filter_(config.ft_filter),
      orientation_filter_(config.orientation.filter),
      friction_(config.friction, params.friction.mu_k),
      admittance_z_(force_loop(config, params.gains)),
      admittance_xy_(config.xy_admittance),
      orientation_(orientation_for_latency(config.orientation, config.command_latency_s, config.period_s)),
      inertia_(config.inertia, params.load, config.period_s),
      safety_(config.safety),
      retract_(config.safety) {
  last_.desired_force_n = config.force.desired_force_n;
}

void HybridController::set_hold(const Pose& hold_RB) noexcept {
  hold_RB_ = hold_RB;
  hold_known_ = true;
}

void HybridController::trigger_stop(SafetyReason reason, TrustedInputs trusted) noexcept {
  if (safety_.stopped()) {  // only take trust away
    if (trusted == TrustedInputs::kNone && retract_.active()) {
      retract_.cancel();
      set_hold(previous_tcp_RB_);
    } else if (trusted == TrustedInputs::kPose) {
      retract_.make_blind();
    }
    return;
  }
  safety_.latch(SafetyVerdict{reason, kNaN});
  const bool retract = config_.safety.on_stop_in_contact == StopInContact::kRetract && started_ &&
                       trusted != TrustedInputs::kNone && contact_;
  if (retract) {
    retract_.begin(previous_tcp_RB_, trusted == TrustedInputs::kPose);
  } else if (started_) {
    set_hold(previous_tcp_RB_);
  } else {
    hold_known_ = false;  // the next valid measured pose becomes the hold pose
  }
}

void HybridController::reset() noexcept {
  safety_.reset();
  retract_.reset();
  started_ = false;
  hold_known_ = false;
  contact_ = false;
  teleop_.reset();
  filter_.reset();
  orientation_filter_.reset();
  admittance_z_.reset();
  admittance_xy_.reset();
  orientation_.reset();
  e_xy_previous_.setZero();
  inertia_.reset();
}

ControllerOutput HybridController::stop(const SafetyVerdict& verdict, const ControllerInput& in, bool pose_ok,
                                        bool ft_ok, double dt, ControllerOutput base) noexcept {
  safety_.latch(verdict);
  double force_n = kNaN;
  if (pose_ok && ft_ok) force_n = load_.compensate(in.ft_SS, in.tcp_RB.q.normalized().toRotationMatrix()).force.norm();
  const bool in_contact = contact_ || force_n >= config_.safety.retract_release_force_n;
  const bool retract = config_.safety.on_stop_in_contact == StopInContact::kRetract && pose_ok &&
                       (force_stop(verdict.reason) || in_contact);
  ControllerOutput out = base;
  out.safety = safety_.reason();
  out.brake = false;
  out.safety_value = safety_.value();
  if (retract) {
    retract_.begin(in.tcp_RB, !ft_ok);
    const Pose& target = retract_.step(force_n, &in.tcp_RB, dt);
    out.retract_m = retract_.commanded_m();
    if (retract_.active()) {
      out.cmd_RB = target;
      out.retract_end_RB = retract_.end();
      out.retract_speed_m_s = retract_.speed_m_s();
      out.stop_action = StopAction::kRetract;
      last_ = out;
      return out;
    }
  }
  // Hold the last pose known to be good (the measured one may be the bad input).
  if (verdict.reason != SafetyReason::kTimeNotIncreasing && pose_valid(in.tcp_RB))
    set_hold(in.tcp_RB);
  else if (started_)
    set_hold(previous_tcp_RB_);
  else
    hold_known_ = false;
  out.cmd_RB = hold_known_ ? hold_RB_ : nan_pose();
  out.stop_action = StopAction::kHold;
  last_ = out;
  return out;
}

ControllerOutput HybridController::stopped_step(const ControllerInput& in, double dt) noexcept {
  ControllerOutput out = last_;
  out.force_bound_n = kNaN;  // unless this tick's reading is usable
  out.safety = safety_.reason();
  out.safety_value = safety_.value();
  const bool t_ok = std::isfinite(in.t) && in.t > previous_t_;
  const bool pose_ok = t_ok && safety_.pose_usable(in);
  if (t_ok) previous_t_ = in.t;
  if (pose_ok && started_) previous_tcp_RB_ = in.tcp_RB;
  double force_n = kNaN;
  if (pose_ok && safety_.ft_usable(in)) {
    const Mat3 R_RB_SS = in.tcp_RB.q.normalized().toRotationMatrix();
    const Wrench compensated = load_.compensate(in.ft_SS, R_RB_SS);
    force_n = compensated.force.norm();
    out.force_bound_n = SafetySupervisor::raw_force_bound(in, load_.expected_reading_SS(R_RB_SS).force);
    out.external_SS = filter_.step(compensated, dt);  // the filtered view goes on through the stop
  }
  if (retract_.active()) {
    if (std::isnan(force_n)) retract_.make_blind();
    const Pose& target = retract_.step(force_n, pose_ok ? &in.tcp_RB : nullptr, dt);
    out.retract_m = retract_.commanded_m();
    if (retract_.active()) {
      out.cmd_RB = target;
      out.retract_end_RB = retract_.end();
      out.retract_speed_m_s = retract_.speed_m_s();
      out.stop_action = StopAction::kRetract;
      last_ = out;
      return out;
    }
    set_hold(pose_ok ? in.tcp_RB : target);
  }
  // Stopped before any good tick: the first valid measured pose is the one held.
  if (!hold_known_ && pose_valid(in.tcp_RB)) set_hold(in.tcp_RB);
  out.cmd_RB = hold_known_ ? hold_RB_ : nan_pose();
  out.stop_action = StopAction::kHold;
  out.retract_m = retract_.commanded_m();
  last_ = out;
  return out;
}

void HybridController::continue_from(const Pose& measured_RB) noexcept {
  if (!pose_valid(measured_RB)) return;
  base_RB_ = measured_RB;
  last_.cmd_RB = measured_RB;
}

ControllerOutput HybridController::step(const ControllerInput& in, double dt) noexcept {
  if (safety_.stopped()) return stopped_step(in, dt);

  const bool first = !started_;
  if (const SafetyVerdict v = safety_.check_inputs(in, previous_t_, first); !v.ok()) {
    const bool pose_ok = v.reason != SafetyReason::kTimeNotIncreasing && safety_.pose_usable(in);
    ControllerOutput base = last_;
    base.force_bound_n = kNaN;  // not computed on bad inputs
    return stop(v, in, pose_ok, pose_ok && safety_.ft_usable(in), dt, base);
  }
  if (first) {
    started_ = true;
    base_RB_ = in.tcp_RB;
    base_RB_.q.normalize();
    previous_tcp_RB_ = base_RB_;
    safety_.start(base_RB_);
    last_.cmd_RB = base_RB_;
    velocity_p_RB_ = in.tcp_RB.p;
    velocity_stamp_ = in.tcp_stamp;
    v_RB_.setZero();
  }

  const Mat3 R_RB_SS = in.tcp_RB.q.normalized().toRotationMatrix();  // SS is aligned with RE

  ControllerOutput out;
  out.desired_force_n = admittance_z_.desired_force();
  // The raw force limit, unfiltered and before anything else: the largest compensated
  // force the tick's records can have held (bias + load gravity are constant within it).
  // With inertia compensation on, the load's predicted m·a is part of the offset too (the
  // reading had −m·a): the limit is on the contact force, not on the probe's own inertia.
  out.force_bound_n = SafetySupervisor::raw_force_bound(
      in, Vec3(load_.expected_reading_SS(R_RB_SS).force - inertia_.force_SS(R_RB_SS)));
  if (const SafetyVerdict v = safety_.check_raw_force(out.force_bound_n); !v.ok()) {
    ControllerOutput base = last_;
    base.force_bound_n = out.force_bound_n;
    return stop(v, in, true, true, dt, base);
  }

  // External force perception, Eqs. (17)–(20).
  Wrench compensated = load_.compensate(in.ft_SS, R_RB_SS);
  // Friction compensation, Eq. (25), with the tool velocity in RE over the same tick
  // as the (tick-mean) reading. It comes before the filter so that the friction
  // estimate and the force it is removed from belong to the same instant: after a
  // low-pass filter the force lags the velocity and every stroke reversal would
  // subtract friction of the wrong sign. The velocity divides by the time between
  // the pose's stamps, not by the nominal period: a repeated monitor frame (stamp
  // unchanged) keeps the last velocity instead of reading 0 and then 2v.
  if (!first && in.tcp_stamp > velocity_stamp_) {
    v_RB_ = (in.tcp_RB.p - velocity_p_RB_) / (in.tcp_stamp - velocity_stamp_);
    velocity_p_RB_ = in.tcp_RB.p;
    velocity_stamp_ = in.tcp_stamp;
  }
  const Vec3 v_RE = R_RB_SS.transpose() * v_RB_;
  // The load's inertia (optional, not in the paper; zero when off): the reading had −m·a.
  compensated.force += inertia_.force_SS(R_RB_SS);
  contact_ = compensated.force.norm() >= config_.safety.retract_release_force_n || orientation_.in_contact();
  compensated.force = friction_.compensate(compensated.force, v_RE);
  // The contact force along tool Z at the tick's end, on which the approach ends: the
  // compensated mean moved by the extreme record along f_d (a rising touch's last); the mean
  // where extremes are not reported.
  const double raw_end_z = config_.force.desired_force_n < 0.0 ? in.ft_force_min_SS.z() : in.ft_force_max_SS.z();
  const double contact_end_z =
      std::isnan(raw_end_z) ? compensated.force.z() : compensated.force.z() + (raw_end_z - in.ft_SS.force.z());
  // The F/T filter (Sec. 3.2: F_e is the force after filtering and compensation). At the touch
  // it may restart (ForceControlConfig::reseed_filter_at_touch), from the force at the tick's
  // end (where the brake stops the arm), not from its mean, which lags a rising touch.
  Wrench to_filter = compensated;
  if (config_.force.reseed_filter_at_touch && config_.mode == ControlMode::kHybrid &&
      admittance_z_.touches(contact_end_z)) {
    filter_.reset();
    to_filter.force.z() = contact_end_z;
  }
  const Wrench filtered = filter_.step(to_filter, dt);
  const Vec3 F_e = filtered.force;
  // The force whose direction the tool follows (Eq. 43): F_e, or the same
  // compensated force through the orientation loop's own filter.
  const Vec3 F_dir = config_.orientation.own_filter ? orientation_filter_.step(compensated, dt).force : F_e;

  out.external_SS.force = F_e;
  out.external_SS.torque = filtered.torque;
  previous_tcp_RB_ = in.tcp_RB;
  previous_t_ = in.t;

  if (const SafetyVerdict v = safety_.check_force(F_e); !v.ok()) return stop(v, in, true, true, dt, out);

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
  contact_ = contact_ || out.in_contact;

  Pose target;
  if (config_.mode == ControlMode::kHybrid) {
    // Eq. (40): ΔX_RE = (R_RE_TB·S·ΔX_TB + e)·λ' + ẋ_c·Δt·λ   (e enters as its change this tick)
    const Eigen::Vector2d e_xy = admittance_xy_.step(F_e.head<2>(), dt);
    const double xdot_c = admittance_z_.step(F_e.z(), dt, compensated.force.z(), contact_end_z);
    out.stiffness_estimate_n_per_m = admittance_z_.stiffness_estimate();
    if (admittance_z_.touched()) {
      // First touch from the guarded approach: the robot discards its queued
      // approach (Session → RobotInterface::brake) and this target continues from
      // where the arm is, not from the approach it will not finish.
      out.brake = true;
      base.p = in.tcp_RB.p;
    }
    // ... and from where it is turned (the measured orientation lags the targets too).
    const Mat3 R_base = out.brake ? R_RB_SS : R_RB_RE;
    const Vec3 tele_RE = teleop_.delta_RE();
    Vec3 dX_RE;
    dX_RE.x() = tele_RE.x() + (e_xy.x() - e_xy_previous_.x());
    dX_RE.y() = tele_RE.y() + (e_xy.y() - e_xy_previous_.y());
    dX_RE.z() = xdot_c * dt;
    e_xy_previous_.head<2>() = e_xy;
    // Eq. (41): X_tar = X_cur + R_RB_RE · ΔX_RE
    target.p = base.p + R_base * dX_RE;
    // Eq. (48): R_RB_RE' = R_RB_RE · R_RE_RE'
    target.q = Quat(R_base * R_RE_RE2).normalized();
    out.stiffness_kv = admittance_z_.stiffness();
  } else {
    // Teleoperation only: Eq. (2) for position, Eq. (4) for orientation while engaged.
    target.p = base.p + teleop_.delta_RB();
    target.q = teleop_.engaged() ? teleop_.orientation_RB() : base.q.normalized();
  }

  // After a brake the arm is where it was measured, not at the last command.
  if (const SafetyVerdict v = safety_.check_target(target, out.brake ? in.tcp_RB : last_.cmd_RB); !v.ok())
    return stop(v, in, true, true, dt, out);  // the target is never sent
  out.cmd_RB = target;
  out.safety = SafetyReason::kOk;
  base_RB_ = target;
  inertia_.push_target(target);
  last_ = out;
  return out;
}

}  // namespace hrcscan
