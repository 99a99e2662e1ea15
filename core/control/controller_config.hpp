#pragma once
// Every setting of the controller, with its default at the field. The defaults
// are the paper's Section 6 where the paper gives a value; otherwise the choice
// is explained. data/config/controller.yaml spells out the same values.

#include <algorithm>

#include "core/control/types.hpp"

namespace hrcscan {

enum class ControlMode {
  kHybrid,         ///< the paper's HRC method: operator X/Y, force Z, auto orientation (Eqs. 38–48)
  kTeleoperation,  ///< teleoperation only (Eqs. 2 and 4): the paper's baseline
};

enum class FtFilterType { kNone, kLowPass, kMovingMean };

/// Where the Cartesian increment of Eq. (41) is applied.
enum class TargetBase {
  kPreviousTarget,  ///< x_c(t) = x_c(t−1) + Δx (Eq. 37's recursion; the paper assumes x ≈ x_c)
  kCurrentPose,     ///< X_tar = X_cur + R·ΔX_RE, literally Eq. (41)
};

struct TeleoperationConfig {
  Vec3 scale = Vec3(4, 4, 4);  ///< S = diag(s_x, s_y, s_z); the paper: S_x = S_y = 4
  /// R_RE_TB, Eq. (50)
  Mat3 R_RE_TB = (Mat3() << 0, 0, -1, 1, 0, 0, 0, -1, 0).finished();
  /// R_RB_TB, Eq. (50)
  Mat3 R_RB_TB = (Mat3() << 0, 0, -1, -1, 0, 0, 0, 1, 0).finished();
};

struct FtFilterConfig {
  FtFilterType type = FtFilterType::kLowPass;
  /// First-order low-pass cut-off (Hz). The paper filters but gives no figure. 2 Hz
  /// removes the tremor band; in the 1-D model with a perfectly tracking robot it lets
  /// the paper's gains settle at 50 Hz on 500 and 2000 N/m springs, while 10 000 N/m
  /// limit-cycles (tests/unit/test_variable_stiffness_admittance.cpp). With the simulated
  /// probe's inertia in the reading the paper's gains stop at 2 Hz even on the soft
  /// phantoms and need 0.5 Hz (the paper scenarios); the tuned gains hold 2 Hz on the
  /// phantoms and on their 3000 N/m variants (README, "Paper vs tuned gains").
  double cutoff_hz = 2.0;
  int window = 10;  ///< moving-mean window, ticks
};

/// The surface stiffness k_e measured on the guarded approach (StiffnessEstimator),
/// scheduling b (not in the paper: its "variable stiffness" taken one step
/// further). Used when the gains name a reference stiffness
/// (ForceGains::reference_stiffness_n_per_m > 0).
struct StiffnessEstimationConfig {
  /// Forgetting factor of the recursive fit, per approach tick: the estimate
  /// leans on the last ~1/(1 − λ) ticks before the touch, nearest f_d.
  double forgetting = 0.9;
  /// Approach ticks whose force along f_d is below this (N) are not fitted: the
  /// tick the probe touches is part free space, and the contact damping's c·v
  /// steps in at the touch (0.8 N on the phantoms at 0.02 m/s).
  double fit_from_n = 1.0;
  /// A touch with fewer than two fitted ticks (over contact_on_n, or braked ahead of
  /// it, within a tick of fit_from_n) is resolved from its last two tick means when the
  /// earlier one exceeds this (N: part of that tick was in contact, well above the
  /// F/T noise): on a spring at constant approach speed they fix k_e and the contact
  /// point exactly (StiffnessEstimator::touch). At or below it the touch reads as
  /// max_n_per_m. A value above fit_from_n switches the resolution off.
  double touch_tick_from_n = 0.1;
  /// The estimate before any touch (a scan that starts in contact), and the range
  /// it is held to (N/m). Starting at the stiff end makes the unmeasured contact
  /// the slow, stable one; a touch stiffer than one tick can resolve reads as max.
  double initial_n_per_m = 20000.0;
  double min_n_per_m = 100.0;
  double max_n_per_m = 20000.0;
};

struct ForceControlConfig {
  double desired_force_n = -5.0;  ///< f_d (negative: pressing), the paper: −5 N
  /// Optional anti-windup: |∫Δf dt| is clamped to this (N·s). <= 0 disables (the paper's law).
  double integral_limit_ns = 0.0;
  /// The guarded approach (a departure from Eq. 37, whose free-space approach
  /// ẋ_c = (k_p|f_d| + k_i|f_d|t)/b is unbounded — 0.36 m/s at once with gains
  /// tuned for a stiff contact — or, with a large b, crawls): out of contact the
  /// tool moves towards the surface at exactly this speed (m/s) and ∫Δf is not
  /// charged; in contact ẋ_c of Eq. (37) is held to [−max_retract, +max_approach]
  /// and ∫Δf is not charged further while held at a limit (conditional
  /// integration). 0: the paper's law, unlimited.
  double max_approach_speed_m_s = 0.02;
  /// The approach ends when the force along f_d exceeds this (N; the default 90 % of
  /// |f_d|): on a soft surface the guarded speed loads the spring quickly, and the
  /// brake at this force leaves the law 0.5 N to close. At that tick ∫Δf is set to
  /// its rest value −f_d/k_i (so the law rests at f_d instead of first retreating to
  /// the force its proportional path alone would hold, k_p|f_d|/(k_p + 1)) and the
  /// robot is asked to brake (ControllerOutput::brake). Compared with the force at the
  /// tick's end (see touch_force_limit_n).
  double contact_on_n = 4.5;
  /// At the touch (the tick the approach ends) the F/T filter restarts from that tick's
  /// compensated force (along tool Z its end, the extreme record, where the brake stops the
  /// arm) instead of carrying the approach's ramp (not in the paper). A
  /// first-order low-pass of time constant τ reads a ramp of rate r = k_e·v late by τ·r:
  /// 8 N on 5000 N/m at 20 mm/s behind the 2 Hz filter, so after the brake the law saw
  /// ~2 N where the surface gave ~7 N and went on pressing (true peak 8.8 N against the
  /// EC emulator at 30 ms of lookahead). false: the filter runs through the touch.
  bool reseed_filter_at_touch = false;
  /// The approach also ends a tick early when the force along f_d at the end of this
  /// tick (its extreme record; the tick mean where the records' extremes are not
  /// reported), above contact_off_n, plus its rise since the end of the last tick would
  /// pass this (N; not in the paper): the arm brakes before the next tick adds another
  /// k_e·v·T (4 N on 10 000 N/m at 20 mm/s and 50 Hz; 0.12 N on 300 N/m, where it
  /// changes nothing), so the touch stays below about this plus one tick's rise of the
  /// first partial tick. 0: off (the approach ends on contact_on_n alone).
  double touch_force_limit_n = 0.0;
  /// How long the arm goes on after a brake (s; RobotTiming::brake_coast_s, set with the
  /// command latency from the robot's timing, not read from the controller's file): the early
  /// touch of touch_force_limit_n looks that much further ahead, (1 + coast/T) ticks of rise.
  /// TT 0; the speed channel its delay and deceleration (30 ms at 20 ms, 1 m/s², 20 mm/s).
  double brake_coast_s = 0.0;
  /// The touch's bound (not in the paper; both > 0 and touch_force_limit_n on, else off): out of
  /// contact the tool approaches no faster than keeps the worst touch on a spring of
  /// touch_stiffness_n_per_m within touch_peak_n. The first tick that feels the surface sees only
  /// part of a tick's rise, so the approach may go on to the next tick's end (the early touch
  /// holds that tick's force to L/(2 + c), L = touch_force_limit_n) and the arm then for
  /// brake_coast_s, c = coast/T ticks at a control period T: the worst touch is
  /// L/(2 + c) + (1 + c)·k·v·T, so v ≤ (touch_peak_n − L/(2 + c)) / ((1 + c)·k·T). For 7 N, 7.5 N
  /// and 10 000 N/m at 50 Hz: TT (no coast) 20 mm/s, the speed channel (30 ms of coast) 11 mm/s,
  /// where 20 mm/s had made a 12 N touch.
  double touch_stiffness_n_per_m = 0.0;  ///< the stiffest surface the touch is bounded on (N/m)
  double touch_peak_n = 0.0;             ///< the worst touch allowed there (N; at least touch_force_limit_n)

  /// The speed of the guarded approach at a control period of `dt` (m/s):
  /// max_approach_speed_m_s, no faster than the touch's bound allows (touch_stiffness_n_per_m).
  double approach_speed_m_s(double dt) const noexcept {
    if (!(touch_stiffness_n_per_m > 0.0 && touch_peak_n > 0.0 && touch_force_limit_n > 0.0 && dt > 0.0))
      return max_approach_speed_m_s;
    const double c = brake_coast_s / dt;
    const double room = std::max(0.0, touch_peak_n - touch_force_limit_n / (2.0 + c));  // > 0 as parsed
    return std::min(max_approach_speed_m_s, room / ((1.0 + c) * touch_stiffness_n_per_m * dt));
  }
  /// Contact is lost when the force along f_d falls below this (N): the guarded
  /// approach resumes (∫Δf frozen).
  double contact_off_n = 0.5;
  /// |ẋ_c| away from the surface is limited to this (m/s) in contact; 0: no limit.
  double max_retract_speed_m_s = 0.05;
  /// With the guarded approach on: in contact ẋ_c into the surface is also held to
  /// this force rate over the surface's measured stiffness, max_press_rate / k̂_e
  /// (N/s; k̂_e the approach's estimate, before any touch its initial value). The
  /// force stop sees a crossing of max_force_n at most a tick (a tick and a half on
  /// a tick mean) late, and the arm stops a few ms after the brake. The contact's
  /// |F| rises faster than the normal press (friction while the tool turns: up to
  /// 4.6 N in a tick at 100 N/s behind 100 ms in the simulator, 25.8 N peak): 75 N/s,
  /// 1.5 N per tick, keeps the true peak at 22–23 N on the estimator's 20 000 N/m
  /// (where the 0.02 m/s limit alone is 8 N per tick). Below 3750 N/m
  /// max_approach_speed is the lower bound. 0: no limit.
  double max_press_rate_n_per_s = 75.0;
  StiffnessEstimationConfig stiffness_estimation;
  /// Dead-time compensation (dead_time_compensation.hpp; not in the paper; off by default):
  /// in contact, Δf is taken on the force the targets in flight beyond this latency (s)
  /// will add, so the loop sees this latency whatever the robot's
  /// (ControllerConfig::command_latency_s). The gains' own reference latency, when they name
  /// one, takes its place; their latency schedule (latency_schedule.hpp) then acts only
  /// below it. Its model is the spring k̂_e alone: exact on a spring (tests), it helps on
  /// the simulated chest at 60 ms and rings on the damped soft belly at 120 ms (README,
  /// "Robust tuning"). 0: off (the paper's law: the loop sees the whole latency).
  double compensate_latency_beyond_s = 0.0;
};

/// Classical admittance on X/Y of RE, Eq. (40): m·ë + b·ė + k·e = F'_e.
/// The paper gives no values; these yield about 2 mm per newton of residual
/// tangential force and settle in ~0.4 s.
struct XyAdmittanceConfig {
  double mass_kg = 0.0;
  double damping_ns_per_m = 200.0;
  double stiffness_n_per_m = 500.0;
  double max_offset_m = 0.02;  ///< |e| is limited to this
};

/// Coulomb friction compensation: the friction μ̂_k·max(0, −F_ez), which acted against
/// the motion, added back along it (Eq. 25 as a direction; friction_compensation.hpp).
struct FrictionCompensationConfig {
  bool enabled = true;
  /// Below this tool speed (m/s, in RE's XY plane) contact is static: no compensation (Sec. 3.2).
  double static_speed_m_per_s = 0.002;
};

struct OrientationConfig {
  bool enabled = true;
  /// θ_thresh of Eq. (45): the largest turn per control tick (rad). The paper gives
  /// no figure; 1°/tick = 50°/s (reached only beyond gain·angle > 1°, i.e. 5° off).
  double max_step_rad = 1.0 * 3.14159265358979323846 / 180.0;
  /// Contact is entered when |F_e| rises above this (N) ...
  double contact_on_n = 1.5;
  /// ... and left when it falls below this (N): hysteresis against chatter.
  double contact_off_n = 0.75;
  /// No turn while the angle to −F_e is below this (rad); 0 is the paper's law.
  double deadband_rad = 0.0;
  /// The fraction of the misalignment turned per tick before θ_thresh applies:
  /// θ = min(gain·angle, θ_thresh). 1 is Eq. (45) literally: a dead-beat loop that,
  /// behind the 2 Hz F/T filter, rings through the probe's inertia in the reading
  /// (README, "The orientation loop") and makes a run's angles hinge on single ticks.
  /// 0.2 (a departure from the paper): a first-order loop, time constant ~5 ticks.
  double gain = 0.2;
  /// The command latency (s) `gain` and `max_step_rad` were chosen for (not in the
  /// paper). Behind a longer latency L both are divided by α = (L + T)/(L_ref + T)
  /// (latency_schedule.hpp): the loop, an integrator behind the robot's delay and the
  /// F/T filter, keeps its phase margin. 0.2/tick is well damped at the paper's timing
  /// (lookahead 20 ms = one period) and rings into a limit cycle at 1°/tick behind
  /// 120 ms. Never sped up below L_ref. 0: no scheduling.
  double reference_latency_s = 0.02;
  /// The force whose direction the tool follows. By default F_e itself (the
  /// paper: one filter for force and direction). With `own_filter`, the
  /// compensated force through this filter instead: the direction may then be
  /// followed faster than the force loop can tolerate in its magnitude (a surface
  /// with ridges turns its normal faster than a 0.5 Hz force filter passes).
  bool own_filter = false;
  FtFilterConfig filter{FtFilterType::kLowPass, 4.0, 10};
};

/// Optional: removes the load's inertial force m·a from the F/T reading, with a
/// predicted from the controller's own recent targets (the robot follows them
/// `delay_ticks` behind, interpolating linearly within each tick — measured in
/// the simulator and to be measured on a robot). Not in the paper.
struct InertiaCompensationConfig {
  bool enabled = false;
  int delay_ticks = 1;                  ///< 1..5
  Vec3 tcp_in_SS_m = Vec3(0, 0, 0.12);  ///< the TCP in SS: the load's CoG relative to the TCP follows
  double gravity_m_s2 = 9.81;           ///< to turn G into a mass
};

/// What a protective stop does while the tool is in contact (and on every force stop).
enum class StopInContact {
  kRetract,  ///< relieve the contact along −tool Z, then hold
  kHold,     ///< hold the pose measured at the stop (the probe keeps pressing with the force it had)
};

struct SafetyConfig {
  /// |F_e| (filtered) above this stops (force_limit); so does the unfiltered bound of the
  /// tick's compensated force from the per-record extremes (force_limit_raw, checked first).
  double max_force_n = 20.0;
  double max_tilt_rad = 45.0 * 3.14159265358979323846 / 180.0;  ///< tool Z from its start direction
  double max_translation_per_tick_m = 0.01;                     ///< |Δp| of the target per tick
  double max_rotation_per_tick_rad = 3.0 * 3.14159265358979323846 / 180.0;
  Vec3 workspace_min_RB = Vec3(-1.0, -1.0, -0.3);  ///< target position box in RB (m)
  Vec3 workspace_max_RB = Vec3(1.0, 1.0, 1.2);
  double max_input_age_s = 0.1;    ///< older F/T, pose or haptic data is stale
  double max_raw_force_n = 290.0;  ///< beyond the sensor's range (ATI mini45: 290 N): invalid
  /// On a force stop, and on any stop while in contact (|F| of the last good tick ≥
  /// retract_release_force_n or the orientation loop's contact state): retract, then hold.
  /// A stop on invalid/stale/non-advancing pose data always holds (a target is an absolute
  /// pose: without a trusted measured one the motion to it is unbounded); a stop on bad F/T
  /// data retracts blind, by retract_max_m (the force may be what broke the reading).
  StopInContact on_stop_in_contact = StopInContact::kRetract;
  /// Retract speed along −tool Z (m/s). 0.05: 1 mm per 20 ms tick, so relieving 25 N on a
  /// 20 000 N/m surface (1.25 mm) takes ~2 ticks beyond the robot's latency, well inside the
  /// 10 mm per tick step limit; slow enough not to jerk the arm away from a person.
  double retract_speed_m_per_s = 0.05;
  /// The retract never goes farther than this (m). 10 mm relieves 25 N on any surface
  /// stiffer than 2500 N/m and takes 0.2 s at the default speed; on a soft phantom
  /// (~500 N/m) a 20 N stop is left at ≤ 5 N.
  double retract_max_m = 0.01;
  /// The retract ends when the tick's compensated (unfiltered, tick-mean) |F| falls below this (N).
  double retract_release_force_n = 1.0;
  /// Once the full distance is commanded, targets keep coming until the measured pose is
  /// within 0.5 mm of it or this long (s), so hold() does not cut off a queued retract.
  double retract_settle_s = 0.5;
};

struct ControllerConfig {
  ControlMode mode = ControlMode::kHybrid;
  double period_s = 0.02;  ///< the paper's 20 ms control cycle
  /// The robot's command latency (s; RobotTiming::command_latency_s): not a key of
  /// controller.yaml but the timing the controller is paired with — the deploy file's
  /// or the scenario's. It scales gains that name a reference latency
  /// (ForceGains::reference_latency_s); 0: not known, the gains are used as they are.
  double command_latency_s = 0.0;
  TargetBase target_base = TargetBase::kPreviousTarget;
  TeleoperationConfig teleoperation;
  FtFilterConfig ft_filter;
  ForceControlConfig force;
  XyAdmittanceConfig xy_admittance;
  FrictionCompensationConfig friction;
  OrientationConfig orientation;
  InertiaCompensationConfig inertia;
  SafetyConfig safety;
};

}  // namespace hrcscan
