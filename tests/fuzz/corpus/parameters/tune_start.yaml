# Where `hrcscan tune` starts its search for stiffness-scheduled gains (b at the
# reference 1000 N/m): a 1-D spring behind 20-120 ms of command latency, the
# default 2 Hz filter and the guarded approach with the brake settle within 1.3 s
# with a first-contact peak of 6.3 N at 300-3000 N/m with these. Not tuned.
gains:
  kp: 1.0
  ki: 4.0
  kd: 0.0
  damping_ns_per_m: 600
  reference_stiffness_n_per_m: 1000
