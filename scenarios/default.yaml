# Default scenario. Until the planner and the NMPC land, the UAV is driven open loop: it hovers
# while the UGV below it drives an accelerating curve, so the relative state shows the
# non-inertial terms of Eq. (1) at work.
name: default
include: [sim, uav, ugv_slow, estimate]
sim:
  duration_s: 10.0
  seed: 1
initial:
  uav_p_NB_N: [1.0, 0.0, 0.5]       # the paper's leader-following point (simulation)
ugv_driver:
  type: open_loop
  open_loop:
    interpolation: linear
    commands:                       # [t (s), v (m/s), omega (rad/s)]
      - [0.0, 0.0, 0.0]
      - [2.0, 0.5, 0.0]
      - [5.0, 0.5, 0.5]
      - [8.0, 0.3, -0.3]
      - [10.0, 0.0, 0.0]
uav_controller:
  type: open_loop
  open_loop:
    interpolation: hold
    commands:                       # [t (s), T (m/s^2), Omega_B x, y, z (rad/s)]
      - [0.0, 9.81, 0.0, 0.0, 0.0]
