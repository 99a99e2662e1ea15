# The paper's teleoperation-only baseline on the chest (Fig. 12): the operator
# alone keeps the contact and the orientation by sight through the haptic
# master (Eqs. 2 and 4); no force control, no orientation adjustment.
#
# Start: the EC66 home, the tip 0.2 m above the true skin at the phantom's
# nominal apex (as in Fig. 10, the probe starts above the phantom); the
# phantom's pose is uncertain (~1 cm, 2 deg), so the robot does not know the
# gap. With the paper's gains the start height shapes the approach (DESIGN.md,
# "Equilibrium needs the integral charged"): the free-space approach charges
# the integral at |f_d| per second, so a short approach (a few mm) touches
# softly and then creeps towards f_d for ~10 s; from 0.2 m the integral is
# charged on arrival and the force settles within a second.
name: chest_teleop_only
phantom: chest
operator: volunteer_a
mode: teleoperation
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
params: ../params/paper.yaml
load: truth
# As the HRC scenario: the robot follows each target within one tick.
timing: {lookahead_s: 0.02}
