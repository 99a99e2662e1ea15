# The load, friction and gains behind data/logs/example_ticks.csv
# (scripts/make_example_ticks.py generates the log from these closed forms).
load:
  gravity_n: 4.9
  com_m: [0.002, -0.001, 0.05]
  force_bias_n: [0.1, -0.2, 0.3]
  torque_bias_nm: [0.01, 0.0, -0.02]
friction:
  mu_k: 0.6
gains:
  kp: 0.08
  ki: 0.1
  kd: 0.3
  damping_ns_per_m: 100.0
