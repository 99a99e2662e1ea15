# Force gains for the speed channel (robot.command_channel: speed, moveBySpeedl; issue 22), tuned
# in simulation through the channel's model (sim/speed_playback.hpp: acc 1 m/s^2, arot 5 rad/s^2,
# t 0.06 s, as data/deploy/loopback.yaml) at command delays of 10, 20, 40 and 80 ms (chosen by the
# delay + one period: 30, 40, 60 and 100 ms), every set with b scheduled on the stiffness and a
# computed gain margin >= 2 (the TT loop model at that equivalent latency: an approximation of the
# channel), in 7 min 2 s on 2 cores by
#   hrcscan tune --channel speed \
#     --scenarios data/scenarios/tune_belly.yaml,data/scenarios/tune_chest.yaml,data/scenarios/tune_spring.yaml \
#     --latency-points 0.01,0.02,0.04,0.08 --schedule-reference 1000 --stiff 300,0,3000 \
#     --heights 0.005,0.05 --min-gain-margin 2 --seeds 1 --budget 100 --out data/params/tuned_speed.yaml
# Validated for a delay of 10-30 ms (equivalent 30-50 ms): at 40 ms the 5000 N/m undamped spring
# stopped once. `hrcscan deploy` refuses these gains on the TT channel and tuned.yaml on this one.
# What that command printed:
# Tuned by `hrcscan tune` (NLopt crs2 then cobyla, 100 evaluations per set) on 18 variant(s) x 1 seed(s):
# latency 0.01-0.08 s (one set tuned at each), stiffness 300-5000 N/m, start heights 0.005,0.05 m, b scheduled on the estimated stiffness.
# Through the speed channel (moveBySpeedl; acc 1 m/s^2, arot 5 rad/s^2, t 0.06 s): the latencies are its delay; deploy chooses a set by the delay + one period (0.02 s).
# Constraint: a computed gain margin >= 2 at each set's latency over the stiffness range (undamped and the phantoms' damping).
# At 10 ms: cost (max + mean over runs of RMS error + overshoot and settling penalties) 4.0708, first-contact peak 9.077 N.
# Stability boundary: stable up to a lookahead of 0.087 s at 5000 N/m (the hand still).
# Computed: gain margin 2.04 (phase margin 62 deg) behind 0.03 s over 300-5000 N/m, contact damping 0 and 40 N*s/m: the worst at 300 N/m, 40 N*s/m, where it would ring at 15.9 Hz (linearised loop, ideal TT playback, k_e known; core/control/force_loop_margin.hpp).
# At 20 ms: cost (max + mean over runs of RMS error + overshoot and settling penalties) 10.578, first-contact peak 11.239 N.
# Stability boundary: stable up to a lookahead of 0.050 s at 5000 N/m (the hand still).
# Computed: gain margin 2.3 (phase margin 39 deg) behind 0.04 s over 300-5000 N/m, contact damping 0 and 40 N*s/m: the worst at 300 N/m, 40 N*s/m, where it would ring at 10.9 Hz (linearised loop, ideal TT playback, k_e known; core/control/force_loop_margin.hpp).
# At 40 ms: cost (max + mean over runs of RMS error + overshoot and settling penalties) 11.8761, first-contact peak 12.847 N.
# Stability boundary: stable up to a lookahead of 0.051 s at 5000 N/m (the hand still).
# Computed: gain margin 2.32 (phase margin 36 deg) behind 0.06 s over 300-5000 N/m, contact damping 0 and 40 N*s/m: the worst at 300 N/m, 40 N*s/m, where it would ring at 6.57 Hz (linearised loop, ideal TT playback, k_e known; core/control/force_loop_margin.hpp).
# At 80 ms: cost (max + mean over runs of RMS error + overshoot and settling penalties) 37.6195, first-contact peak 16.126 N.
# Stability boundary: stable up to a lookahead of 0.087 s at 5000 N/m (the hand still).
# Computed: gain margin 3.06 (phase margin 49 deg) behind 0.1 s over 300-5000 N/m, contact damping 0 and 40 N*s/m: the worst at 300 N/m, 40 N*s/m, where it would ring at 3.62 Hz (linearised loop, ideal TT playback, k_e known; core/control/force_loop_margin.hpp).
# Validation on seeds not used for tuning (targets met of 54 runs): 23 @10 ms, 24 @15 ms, 22 @20 ms, 23 @30 ms, 20 @40 ms, 24 @60 ms, 24 @80 ms.
# A validation run stopped at 40 ms (tune_spring h 0.005 m, seed 1001).
gains:
  kp: 0.027648008677521613
  ki: 0.5
  kd: 0.05
  damping_ns_per_m: 100.00000000000004
  reference_stiffness_n_per_m: 1000
  reference_latency_s: 0.03
  by_latency:
    - {reference_latency_s: 0.04, kp: 2.2041558281258498, ki: 3.58721082849976, kd: 0.05, damping_ns_per_m: 308.3855894268548, reference_stiffness_n_per_m: 1000}
    - {reference_latency_s: 0.06, kp: 1.9705786738038622, ki: 2.3013392209332766, kd: 0.04501128621749942, damping_ns_per_m: 340.34305990306393, reference_stiffness_n_per_m: 1000}
    - {reference_latency_s: 0.1, kp: 1.7598029267227941, ki: 0.5094374675872095, kd: 0.049571825784847506, damping_ns_per_m: 611.2138923054666, reference_stiffness_n_per_m: 1000}
  validated: {latency_s: [0.03, 0.05], stiffness_n_per_m: [300, 5000], command_channel: speed}
