period_s: 0.02
controller: {file: ../config/controller.yaml, force: {desired_n: -5.0}}
params: [../params/paper.yaml, ../params/emulator.yaml]
timing: {lookahead_s: 0.1, jitter_s: 0.002}
robot: {address: 127.0.0.1, lookahead_s: 0.1, max_tracking_error_deg: [1, 1, 1, 1, 1, 1]}
ft: {counts_per_force: 1000000, free_space_limit_n: 1.0}
haptic: {bind_address: 127.0.0.1, port: 49200, sender_address: ""}
