period_s: 0.02
controller: {file: ../config/}
ft: {counts_per_force: 1000000, free_space_limit_n: 1.0}
haptic: {bind_fig/}
ft: {counts_per_force: 1000000200, sender_address: ""}
