# Force gains tuned in simulation (an arm one tick behind its targets, before the
# robot's timing was simulated) by
#   hrcscan tune --scenarios data/scenarios/tune_belly.yaml,data/scenarios/tune_chest.yaml,data/scenarios/tune_chest_stiff.yaml \
#     --seeds 2 --budget 200 --duration 12 --stiff 3000 --out data/params/tuned.yaml
# Re-validated with the robot's timing, the guarded approach and the brake
# (seeds 1001-1003, both phantoms and their 3000 N/m variants, from 5 mm and 0.2 m):
#   hrcscan compare-gains --scenarios data/scenarios/tune_belly.yaml,data/scenarios/tune_chest.yaml \
#     --gains data/params/paper.yaml,data/params/tuned.yaml --seeds 1001,1002,1003 --stiff 0,3000 \
#     --latency 0.02,0.06,0.12 --heights 0.005,0.2 --duration 8
# At a 20 ms lookahead: no stop, settled within 0.5 s, first-contact peak <= 5.9 N,
# steady RMS <= 0.19 N. At 60 ms 18 of 24 runs do not settle; at 120 ms 8 of 24 stop:
# these gains hold for a 20 ms lookahead only (README, "Robust tuning"), and deploy
# refuses them at any other latency.
gains:
  kp: 3.856928370542079
  ki: 13.292535016876682
  kd: 0.0007301636866421797
  damping_ns_per_m: 54.25554553839759
  validated: {latency_s: [0.02, 0.02], stiffness_n_per_m: [300, 3000]}
