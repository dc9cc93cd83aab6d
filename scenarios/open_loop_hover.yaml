# Open-loop hover: the UAV is driven by a command table (hover thrust) while the UGV below it
# drives an accelerating curve through the paper's medium forest, so the relative state shows the
# non-inertial terms of Eq. (1) at work and the LiDAR sees the pillars move in N. Used by the
# dynamics and sensing tests and `bench physics` (the physics tick without the UAV stack's cost).
name: open_loop_hover
include: [sim, uav, ugv_slow, estimate, forest_medium, lidar, perception, planners]
world:
  random_forest:
    keep_out: [[0.0, 0.0, 3.0]]     # [x, y, radius] (m): the start of both robots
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
