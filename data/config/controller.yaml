# hrcscan controller configuration — the default (the paper's Section 6 where
# the paper gives a value). Units SI; keys ending in _deg take degrees.
# Gains (kp, ki, kd, b), load and friction come from a parameters file (--params).
mode: hybrid                 # hybrid (the paper's HRC method) | teleoperation (Eqs. 2, 4 only)
period_s: 0.02               # control cycle: the paper's 20 ms
target_base: previous_target # previous_target (x_c recursion of Eq. 37) | current_pose (Eq. 41 literally)

teleoperation:               # Eqs. (1)-(4), (50)
  scale: [4, 4, 4]           # S = diag(s_x, s_y, s_z); the paper: S_x = S_y = 4
  R_RE_TB: [[0, 0, -1], [1, 0, 0], [0, -1, 0]]
  R_RB_TB: [[0, 0, -1], [-1, 0, 0], [0, 1, 0]]

ft_filter:                   # applied after gravity/bias compensation
  type: lowpass              # none | lowpass | moving_mean
  cutoff_hz: 2.0              # first-order low-pass. 2 Hz: the tuned gains are stable on the phantoms and
                             # their 3000 N/m variants; the paper gains need 0.5 Hz with the probe's inertia (README)
  window: 10                 # moving_mean only, ticks

force:                       # Eqs. (32)-(37)
  desired_force_n: -5.0      # f_d; negative = pressing (the paper: -5 N)
  integral_limit_ns: 0       # anti-windup |∫Δf dt| limit in N·s; 0 = off (the paper's law)
  max_approach_speed_m_s: 0.02  # out of contact: towards the surface at this speed, ∫Δf frozen; in
                             #   contact ẋ_c no faster into it, ∫Δf not charged while held. A
                             #   departure from Eq. (37), whose approach (k_p|f_d| + k_i|f_d|t)/b is
                             #   unbounded. 0 = the paper's law
  contact_on_n: 4.5          # the approach ends above this force along f_d (90 % of |f_d|): the robot
                             #   brakes (its queued approach discarded), ∫Δf takes its rest value
                             #   −f_d/k_i, Eq. (37) closes the rest
  reseed_filter_at_touch: true  # at the touch the F/T filter restarts from the tick's force: the
                             #   low-pass reads the approach's ramp k_e·v late by k_e·v/(2π f_c), 8 N
                             #   on 5000 N/m, and the law would press on after the brake. false: off
  touch_force_limit_n: 7.0    # ... and a tick early when the force at the tick's end plus its last rise
                             #   would pass this: on 10 000 N/m a tick of approach adds 4 N. 0: off
  touch_stiffness_n_per_m: 10000  # the approach is no faster than keeps the worst touch on a spring this
  touch_peak_n: 7.5          #   stiff within this: the early touch's worst, L/(2+c) + (1+c)·k·v·T with c the
                             #   brake's coast in ticks. TT at 50 Hz 20 mm/s, the speed channel 11 mm/s
                             #   (its 30 ms of coast: 20 mm/s made 12 N). 0, 0: off
  contact_off_n: 0.5         # contact lost below this: the guarded approach resumes
  max_retract_speed_m_s: 0.05   # |ẋ_c| away from the surface; 0 = off
  max_press_rate_n_per_s: 75  # in contact ẋ_c into the surface also <= this / k̂_e (the stiffness
                             #   estimate below): a press the force stop catches within a tick, 1.5 N
                             #   per tick on 20 000 N/m; below 3750 N/m max_approach_speed binds. 0 = off
  compensate_latency_beyond_s: 0  # dead-time compensation (a Smith predictor, not in the paper; off):
                             #   in contact the loop acts on the force the targets already in flight
                             #   beyond this latency will add (k̂_e times their displacement, through
                             #   the F/T filter), so it sees this latency whatever the robot's. Exact
                             #   on a spring; on the damped phantoms it helps at 60 ms, not at 120 ms
                             #   (README, "Robust tuning"). 0 = off
  stiffness_estimation:      # k_e measured on the guarded approach: a recursive least squares line
                             #   through force along f_d against the commanded displacement, fitted
                             #   at the touch and kept in contact; it schedules b = b_ref·k̂_e/k_ref
                             #   when the gains name reference_stiffness_n_per_m
    forgetting: 0.9          # per approach tick (~10 ticks before the touch weigh)
    fit_from_n: 1.0          # approach ticks below this force are not fitted (the touch's own tick)
    initial_n_per_m: 20000   # before any touch (a scan started in contact): the stiff, slow end
    min_n_per_m: 100         # the estimate is held to this range; a touch too stiff for one tick
    max_n_per_m: 20000       #   to resolve reads as max

xy_admittance:               # Eq. (40): m ë + b ė + k e = F'_e on RE x/y
  mass_kg: 0
  damping_ns_per_m: 200
  stiffness_n_per_m: 500
  max_offset_m: 0.02

friction_compensation:       # Eq. (25)
  enabled: true
  static_speed_m_per_s: 0.002

orientation:                 # Eqs. (42)-(48)
  enabled: true
  max_step_deg: 1.0          # θ_thresh per tick (the paper gives none)
  gain: 0.2                  # turn gain·angle per tick (Eq. 45 is gain 1: it rings, README)
  reference_latency_s: 0.02  # the command latency gain and max_step are for: behind a longer
                             #   latency L both are divided by (L + T)/(0.02 + T) (not in the
                             #   paper; 0 = never); 0.2/tick rings at 1°/tick behind 120 ms
                             # filter: {type: lowpass, cutoff_hz: 2}  # own F/T filter for the
                             #   direction; without it the direction of F_e (the paper)
  contact_on_n: 1.5          # enter contact above |F_e| ...
  contact_off_n: 0.75        # ... leave below (hysteresis)
  deadband_deg: 0

inertia_compensation:        # not in the paper: remove the load's m·a from the reading,
  enabled: false             #   a predicted from our own targets (the robot delay_ticks behind)
  delay_ticks: 1             # the simulator's inner loop; measure it on a robot first
  tcp_in_SS_m: [0, 0, 0.12]  # the TCP in SS (the shipped probe: tip 0.12 m out along Z)
  gravity_m_s2: 9.81

safety:                      # every stop is latched and names its reason (tick log `safety`)
  max_force_n: 20            # |F_e| (filtered) above this stops (force_limit); so does the tick's raw
                             #   compensated force, bounded from the F/T records' per-axis min/max,
                             #   unfiltered and checked first (force_limit_raw)
  max_tilt_deg: 45
  max_translation_per_tick_m: 0.01
  max_rotation_per_tick_deg: 3
  workspace_min_m: [-1.0, -1.0, -0.3]
  workspace_max_m: [1.0, 1.0, 1.2]
  max_input_age_s: 0.1
  max_raw_force_n: 290       # beyond the sensor's range: invalid reading
  on_stop_in_contact: retract  # retract | hold. On a force stop or any stop in contact: back off along
                             #   -tool Z until |F| < retract_release_force_n or retract_max_m, then hold.
                             #   Bad pose data: always hold (no trusted pose to move from); bad F/T data:
                             #   retract blind by retract_max_m (the force may be what broke the reading)
  retract_speed_m_per_s: 0.05  # 1 mm per 20 ms tick: 25 N on 20 000 N/m (1.25 mm) relieved in ~2 ticks
                             #   beyond the robot's latency; max 0.25
  retract_max_m: 0.01        # never farther than this (10 mm: 0.2 s; relieves 25 N above 2500 N/m)
  retract_release_force_n: 1.0  # the retract ends below this compensated |F| (tick mean, unfiltered)
  retract_settle_s: 0.5      # after the full distance is commanded, wait this long at most for the
                             #   robot to reach it before hold() (which clears a queued retract)
