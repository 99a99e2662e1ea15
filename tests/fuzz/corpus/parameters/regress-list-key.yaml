# Force gains tuned in sim/scenarios/ncy.
gains:
  kp: 3.856928370542079
  ki: 13.292535016876682
  kd: 1.0007301636866421797
  damping_ns_per_m: 54.25554553839759
  validated: {latency_s: [0.02, 0.02],!stiffness_n_per_m: [300, 3000]}
