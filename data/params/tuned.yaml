# Force gains tuned in simulation with the robot's timing (issue 22): a latency schedule, one set
# tuned at each of 20, 40, 60, 120, 200 and 400 ms of TT lookahead (the robot runs the set for the
# smallest latency at or above its own, sped up to it; core/control/latency_schedule.hpp), every
# set with b scheduled on the stiffness measured at the touch, and every set held to a computed
# gain margin >= 2 on the linearised force loop at its latency over 300-5000 N/m, undamped and
# with the phantoms' 40 N*s/m (core/control/force_loop_margin.hpp), in 7 min 48 s on 2 cores
# (NLopt CRS2 then COBYLA, seed 1) by
#   hrcscan tune --scenarios data/scenarios/tune_belly.yaml,data/scenarios/tune_chest.yaml,data/scenarios/tune_spring.yaml \
#     --latency-points 0.02,0.04,0.06,0.12,0.2,0.4 --schedule-reference 1000 --stiff 300,0,3000 \
#     --heights 0.005,0.05 --min-gain-margin 2 --seeds 1 --budget 100 --out data/params/tuned.yaml
# (18 variants per set: both phantoms and an undamped flat spring at 300 N/m, their own stiffness
# (5000 N/m for the spring) and 3000 N/m, from 5 mm and 5 cm). The sets from 120 ms on meet no
# first-contact peak of 7.5 N on every variant (the stroked chest's ribs within 3 s of the touch,
# README "Robust tuning"); validated up to 200 ms (a 3000 N/m chest run stopped at 300 ms).
# What that command printed:
# Tuned by `hrcscan tune` (NLopt crs2 then cobyla, 100 evaluations per set) on 18 variant(s) x 1 seed(s):
# latency 0.02-0.4 s (one set tuned at each), stiffness 300-5000 N/m, start heights 0.005,0.05 m, b scheduled on the estimated stiffness.
# Constraint: a computed gain margin >= 2 at each set's latency over the stiffness range (undamped and the phantoms' damping).
# At 20 ms: cost (max + mean over runs of RMS error + overshoot and settling penalties) 2.55165, first-contact peak 7.161 N.
# Stability boundary: stable up to a lookahead of 0.737 s at 5000 N/m (the hand still).
# Computed: gain margin 2.01 (phase margin 22 deg) behind 0.02 s over 300-5000 N/m, contact damping 0 and 40 N*s/m: the worst at 300 N/m, 40 N*s/m, where it would ring at 25 Hz (linearised loop, ideal TT playback, k_e known; core/control/force_loop_margin.hpp).
# At 40 ms: cost (max + mean over runs of RMS error + overshoot and settling penalties) 3.173, first-contact peak 7.275 N.
# Stability boundary: stable up to a lookahead of 1.000 s at 5000 N/m (the hand still).
# Computed: gain margin 2.27 (phase margin 26 deg) behind 0.04 s over 300-5000 N/m, contact damping 0 and 40 N*s/m: the worst at 300 N/m, 40 N*s/m, where it would ring at 8.87 Hz (linearised loop, ideal TT playback, k_e known; core/control/force_loop_margin.hpp).
# At 60 ms: cost (max + mean over runs of RMS error + overshoot and settling penalties) 9.03668, first-contact peak 7.443 N.
# Stability boundary: stable up to a lookahead of 1.000 s at 5000 N/m (the hand still).
# Computed: gain margin 2.01 (phase margin 47 deg) behind 0.06 s over 300-5000 N/m, contact damping 0 and 40 N*s/m: the worst at 300 N/m, 40 N*s/m, where it would ring at 7.17 Hz (linearised loop, ideal TT playback, k_e known; core/control/force_loop_margin.hpp).
# At 120 ms: cost (max + mean over runs of RMS error + overshoot and settling penalties) 4.67293, first-contact peak 9.676 N.
# Stability boundary: stable up to a lookahead of 1.000 s at 5000 N/m (the hand still).
# Computed: gain margin 2 (phase margin 40 deg) behind 0.12 s over 300-5000 N/m, contact damping 0 and 40 N*s/m: the worst at 300 N/m, 40 N*s/m, where it would ring at 3.32 Hz (linearised loop, ideal TT playback, k_e known; core/control/force_loop_margin.hpp).
# At 200 ms: cost (max + mean over runs of RMS error + overshoot and settling penalties) 8.57529, first-contact peak 12.696 N.
# Stability boundary: stable up to a lookahead of 1.000 s at 5000 N/m (the hand still).
# Computed: gain margin 2.43 (phase margin 29 deg) behind 0.2 s over 300-5000 N/m, contact damping 0 and 40 N*s/m: the worst at 426.4 N/m, 0 N*s/m, where it would ring at 0.809 Hz (linearised loop, ideal TT playback, k_e known; core/control/force_loop_margin.hpp).
# At 400 ms: cost (max + mean over runs of RMS error + overshoot and settling penalties) 37.1346, first-contact peak 17.215 N.
# Stability boundary: stable up to a lookahead of 1.000 s at 5000 N/m (the hand still).
# Computed: gain margin 2.38 (phase margin 46 deg) behind 0.4 s over 300-5000 N/m, contact damping 0 and 40 N*s/m: the worst at 508.4 N/m, 0 N*s/m, where it would ring at 0.522 Hz (linearised loop, ideal TT playback, k_e known; core/control/force_loop_margin.hpp).
# Validation on seeds not used for tuning (targets met of 54 runs): 24 @20 ms, 24 @30 ms, 24 @40 ms, 24 @50 ms, 24 @60 ms, 24 @90 ms, 24 @120 ms, 13 @160 ms, 8 @200 ms, 8 @300 ms, 4 @400 ms.
# A validation run stopped at 300 ms (tune_chest 3000 N/m h 0.05 m, seed 1003).
gains:
  kp: 2.3045607014304292
  ki: 0.6741736145635296
  kd: 0.0002902958928090559
  damping_ns_per_m: 100.00972877857522
  reference_stiffness_n_per_m: 1000
  reference_latency_s: 0.02
  by_latency:
    - {reference_latency_s: 0.04, kp: 2.731170969485298, ki: 1.3096491399963084, kd: 0.0041469103592024865, damping_ns_per_m: 244.2652639454483, reference_stiffness_n_per_m: 1000}
    - {reference_latency_s: 0.06, kp: 0.8639945521388922, ki: 0.5000618515234732, kd: 0.049999829005742624, damping_ns_per_m: 232.1022423876834, reference_stiffness_n_per_m: 1000}
    - {reference_latency_s: 0.12, kp: 0.24713748819649967, ki: 0.7054150236963461, kd: 0.048151023088672695, damping_ns_per_m: 233.86418874098757, reference_stiffness_n_per_m: 1000}
    - {reference_latency_s: 0.2, kp: 2.0834352121957163, ki: 3.1535605236850293, kd: 0.012269314235245583, damping_ns_per_m: 1352.4537016377474, reference_stiffness_n_per_m: 1000}
    - {reference_latency_s: 0.4, kp: 2.3292263563961595, ki: 0.5, kd: 0.038786421103730616, damping_ns_per_m: 2316.072972820382, reference_stiffness_n_per_m: 1000}
  validated: {latency_s: [0.02, 0.2], stiffness_n_per_m: [300, 5000], command_channel: tt}
