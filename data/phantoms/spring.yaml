# An undamped flat spring (issue 22): no contact damping, unlike the phantoms' 40 N·s/m, so
# nothing but the controller damps the contact loop, as on the EC emulator's spring surface
# (tests/emulator) and on tissue whose damping is not known. Flat and uniform: the force
# error is the loop's, not the skin's. Where the belly's apex is, with its pose uncertainty.
name: spring
pose:
  position_m: [0.45, 0.12, 0.15]
  yaw_deg: 0
skin:
  half_length_u_m: 0.16
  half_length_v_m: 0.12
  radius_u_m: 0.0
  radius_v_m: 0.0
contact:
  stiffness_n_per_m: 5000         # the stiffest the tuned gains are validated for; --stiff varies it
  stiffness_variation: 0.0
  damping_ns_per_m: 0
  friction_mu: 0.6
uncertainty:
  position_sigma_m: [0.01, 0.01, 0.005]
  tilt_sigma_deg: 2
  yaw_sigma_deg: 3
