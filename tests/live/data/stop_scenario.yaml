# The belly HRC scan (belly_hrc.yaml) with the force limit lowered to 5.1 N, just past
# f_d = -5 N: the tick's raw force bound passes it at t = 8.84 s, a protective stop
# (force_limit_raw, 5.82 N), and the controller holds for the rest of the 30 s — what
# the live view's browser test checks (tests/live/test_live_browser.py).
name: live_stop
phantom: belly
operator: volunteer_a
mode: hybrid
duration_s: 30
seed: 1
start: {height_m: 0.2}
controller:
  file: ../../../data/config/controller.yaml
  ft_filter: {type: lowpass, cutoff_hz: 0.5}
  orientation: {gain: 0.2, max_step_deg: 2.0, filter: {type: lowpass, cutoff_hz: 5}}
  inertia_compensation: {enabled: true}
  force: {max_approach_speed_m_s: 0, max_retract_speed_m_s: 0}
  safety: {max_force_n: 5.1}
timing: {lookahead_s: 0.02}
params: ../../../data/params/paper.yaml
load: truth
