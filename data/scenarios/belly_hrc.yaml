# The paper's HRC experiment on the belly (Fig. 10): the operator strokes with the
# haptic master (X/Y), the robot keeps f_d = -5 N along the tool axis and turns
# the probe towards the contact normal (Eqs. 38-48). The paper's gains.
#
# Start: the EC66 home, the tip 0.2 m above the true skin at the phantom's
# nominal apex (as in Fig. 10, the probe starts above the phantom); the
# phantom's pose is uncertain (~1 cm, 2 deg), so the robot does not know the
# gap. With the paper's gains the start height shapes the approach (DESIGN.md,
# "Equilibrium needs the integral charged"): the free-space approach charges
# the integral at |f_d| per second, so a short approach (a few mm) touches
# softly and then creeps towards f_d for ~10 s; from 0.2 m the integral is
# charged on arrival and the force settles within a second.
name: belly_hrc
phantom: belly
operator: volunteer_a
mode: hybrid
duration_s: 30
seed: 1
start: {height_m: 0.2}
controller:
  file: ../config/controller.yaml
  # The paper filters the force but gives no cut-off. In simulation the probe's
  # inertia reaches the F/T reading (m*a of each 50 Hz target step), and with
  # k_d = 0.3 the derivative of Eq. (37) closes a loop at the Nyquist rate that
  # is unstable with the 2 Hz default (a translation-step stop within 1 s):
  # 0.5 Hz keeps it stable.
  ft_filter: {type: lowpass, cutoff_hz: 0.5}
  # The orientation loop: its own 5 Hz view of the force direction, a first-order
  # gain of 0.2 per tick (2 deg/tick at most), and the load's inertia removed
  # from the reading. Each turn about the tip moves the probe's centre of gravity
  # and the tick-mean F/T reading sees m*a (about 35x the turn at the Nyquist
  # rate): without inertia_compensation a view faster than ~2 Hz chatters at 25 Hz.
  # (README, "The orientation loop".) Not in the paper, which gives neither.
  orientation: {gain: 0.2, max_step_deg: 2.0, filter: {type: lowpass, cutoff_hz: 5}}
  inertia_compensation: {enabled: true}
  # The paper's law as written: its free-space approach (k_p|f_d| + k_i|f_d|t)/b
  # charges the integral on the way down, which is where its initial overshoot
  # comes from; the default guarded approach (0.02 m/s, integral frozen) is
  # not the paper's.
  force: {max_approach_speed_m_s: 0, max_retract_speed_m_s: 0}
# The robot follows each target within one control tick (TT lookahead = the
# 20 ms period): the timing the paper's figures imply and this reproduction
# assumes. A real EC plays its buffer later (data/deploy: 0.1 s); see the
# robust tuning in the README for what latency does to a gain set.
timing: {lookahead_s: 0.02}
params: ../params/paper.yaml
load: truth
