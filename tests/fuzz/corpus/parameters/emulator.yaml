# The load and friction the protocol emulators play (tests/emulator, build/bin/hrcscan_emulate):
# their Net F/T reports only a frictionless 500 N/m spring surface — a weightless tool, no
# sensor bias, no friction. Their truth, not a real probe's: on a robot identify yours with
# `hrcscan calibrate` (load) and `hrcscan identify-friction` (mu_k).
load:
  gravity_n: 0.0
  com_m: [0, 0, 0]
  force_bias_n: [0, 0, 0]
  torque_bias_nm: [0, 0, 0]
friction:
  mu_k: 0.0
