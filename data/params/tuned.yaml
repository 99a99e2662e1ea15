# Force gains tuned in simulation with the robot's timing: a latency schedule, one set tuned
# at each of 20, 40, 60 and 120 ms of TT lookahead (the robot runs the set for the smallest
# latency at or above its own, sped up to it; core/control/latency_schedule.hpp), from the
# paper's gains, in 5 min 40 s on 2 cores (NLopt CRS2 then COBYLA, seed 1) by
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
# At 40 ms: cost (max + mean over runs of RMS error + overshoot and settling penalties) 2.27245, first-contact peak 5.803 N.
# Stability boundary: stable up to a lookahead of 0.054 s at 3000 N/m (the hand still).
# At 60 ms: cost (max + mean over runs of RMS error + overshoot and settling penalties) 2.40911, first-contact peak 6.152 N.
# Stability boundary: stable up to a lookahead of 0.072 s at 3000 N/m (the hand still).
# At 120 ms: cost (max + mean over runs of RMS error + overshoot and settling penalties) 6.09397, first-contact peak 8.896 N.
# Stability boundary: stable up to a lookahead of 1.000 s at 3000 N/m (the hand still).
# Validation on seeds not used for tuning (targets met of 36 runs): 36 @20 ms, 35 @30 ms, 28 @40 ms, 35 @50 ms, 31 @60 ms, 19 @90 ms, 18 @120 ms.
# At 120 ms the chest and the 3000 N/m variants miss their targets (README, "Robust tuning",
# for why no gain set meets them there); no run stops at any latency.
gains:
  kp: 1.3389870859202195
  ki: 32.2422566860935
  kd: 0.00029813265576595597
  damping_ns_per_m: 22.998981936555236
  reference_latency_s: 0.02
  by_latency:
    - {reference_latency_s: 0.04, kp: 3.2553922260536403, ki: 0.7876153381505381, kd: 0.09181434082871792, damping_ns_per_m: 115.19903059941434}
    - {reference_latency_s: 0.06, kp: 5.550657952909814, ki: 0.18337201270528355, kd: 0.277294648664321, damping_ns_per_m: 419.6095988625628}
    - {reference_latency_s: 0.12, kp: 0.1018324647296775, ki: 0.7037890761327947, kd: 0.043150544299980706, damping_ns_per_m: 136.5570879027246, reference_stiffness_n_per_m: 1000}
  validated: {latency_s: [0.02, 0.12], stiffness_n_per_m: [300, 3000]}
