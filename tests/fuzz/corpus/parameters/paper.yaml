# The paper's Section 6 values: μ_k = 0.6, k_p 0.08, k_i 0.1, k_d 0.3, b 100 N·s/m.
# No load section: identify yours with `hrcscan calibrate`.
friction:
  mu_k: 0.6
gains:
  kp: 0.08
  ki: 0.1
  kd: 0.3
  damping_ns_per_m: 100.0
