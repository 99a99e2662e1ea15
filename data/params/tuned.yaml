# Force gains tuned in simulation with the robot's timing at a 20 ms lookahead, from the
# paper's gains, in 4 min 47 s on 2 cores (NLopt CRS2 then COBYLA, seed 1) by
#   hrcscan tune --scenarios data/scenarios/tune_belly.yaml,data/scenarios/tune_chest.yaml \
#     --latency 0.02,0.02 --latency-reference 0 --schedule-reference 0 --stiff 300,0,3000 \
#     --heights 0.005,0.2 --seeds 1 --budget 150 --no-boundary --out data/params/tuned.yaml
# (12 variants: both phantoms at 300 N/m, their own stiffness and 3000 N/m, from 5 mm and 0.2 m).
# Validated on seeds not used for tuning (1001-1003):
#   hrcscan compare-gains --scenarios data/scenarios/tune_belly.yaml,data/scenarios/tune_chest.yaml \
#     --gains data/params/paper.yaml,data/params/tuned.yaml --seeds 1001,1002,1003 --stiff 0,3000 \
#     --latency 0.02,0.06,0.12 --heights 0.005,0.2 --duration 8
# At a 20 ms lookahead: every target met on all 24 runs (no stop, settled, first-contact peak
# <= 5.9 N, steady RMS <= 0.18 N); with --stiff 300,0,3000 all 36. At 60 ms 18 of 24 runs do not
# settle; at 120 ms 2 of 24 stop: these gains hold for a 20 ms lookahead only (README, "Robust
# tuning"), and deploy refuses them at any other latency.
gains:
  kp: 1.3389870859202184
  ki: 32.242256686093384
  kd: 0.00029813265576583557
  damping_ns_per_m: 22.9989819365554
  validated: {latency_s: [0.02, 0.02], stiffness_n_per_m: [300, 3000]}
