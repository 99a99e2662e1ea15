# Force gains tuned in simulation with the robot's timing: a latency schedule, one set tuned
# at each of 20, 40, 60 and 120 ms of TT lookahead (the robot runs the set for the smallest
# latency at or above its own, sped up to it; core/control/latency_schedule.hpp), from the
# paper's gains, in 8 min 16 s on 2 cores (NLopt CRS2 then COBYLA, seed 1) by
#   hrcscan tune --scenarios data/scenarios/tune_belly.yaml,data/scenarios/tune_chest.yaml \
#     --latency-points 0.02,0.04,0.06,0.12 --schedule-reference 0,0,0,1000 --stiff 300,0,3000 \
#     --heights 0.005,0.2 --seeds 1 --budget 150 --out data/params/tuned.yaml
# (12 variants per set: both phantoms at 300 N/m, their own stiffness and 3000 N/m, from 5 mm
# and 0.2 m; b fixed in the 20-60 ms sets, scheduled on the stiffness measured at the touch in
# the 120 ms set). What that command printed:
# Tuned by `hrcscan tune` (NLopt crs2 then cobyla, 137 evaluations per set) on 12 variant(s) x 1 seed(s):
# latency 0.02-0.12 s (one set tuned at each), stiffness 300-3000 N/m, start heights 0.005,0.2 m.
# At 20 ms: cost (max + mean over runs of RMS error + overshoot and settling penalties) 2.16272, first-contact peak 5.614 N.
# Stability boundary: stable up to a lookahead of 0.033 s at 3000 N/m (the hand still).
# At 40 ms: cost (max + mean over runs of RMS error + overshoot and settling penalties) 2.27228, first-contact peak 5.805 N.
# Stability boundary: stable up to a lookahead of 0.054 s at 3000 N/m (the hand still).
# At 60 ms: cost (max + mean over runs of RMS error + overshoot and settling penalties) 2.40911, first-contact peak 6.152 N.
# Stability boundary: stable up to a lookahead of 0.072 s at 3000 N/m (the hand still).
# At 120 ms: cost (max + mean over runs of RMS error + overshoot and settling penalties) 6.09955, first-contact peak 8.895 N.
# Stability boundary: stable up to a lookahead of 1.000 s at 3000 N/m (the hand still).
# Validation on seeds not used for tuning (targets met of 36 runs): 36 @20 ms, 35 @30 ms, 28 @40 ms, 35 @50 ms, 31 @60 ms, 19 @90 ms, 18 @120 ms.
# At 120 ms the chest and the 3000 N/m variants miss their targets (README, "Robust tuning",
# for why no gain set meets them there); no run stops at any latency.
gains:
  kp: 1.3389870859202184
  ki: 32.242256686093384
  kd: 0.00029813265576583557
  damping_ns_per_m: 22.9989819365554
  reference_latency_s: 0.02
  by_latency:
    - {reference_latency_s: 0.04, kp: 3.2588815306223697, ki: 0.7868279776411591, kd: 0.09168034675756813, damping_ns_per_m: 115.18483224283122}
    - {reference_latency_s: 0.06, kp: 5.5506579529096385, ki: 0.1833720127053124, kd: 0.2772946486643183, damping_ns_per_m: 419.60959886262805}
    - {reference_latency_s: 0.12, kp: 0.13934929077584496, ki: 0.7158569014108492, kd: 0.04331552973481042, damping_ns_per_m: 139.31545319270506, reference_stiffness_n_per_m: 1000}
  validated: {latency_s: [0.02, 0.12], stiffness_n_per_m: [300, 3000]}
