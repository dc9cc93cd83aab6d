# Directional landing (paper Sec. V): approach the deck from behind (N's -x side), hold 1 m above
# and 1.5 m back, fly over the pad and descend onto it while the UGV turns on the spot at 0.5 rad/s
# and then drives a curve. The deck is excluded from the obstacle points; success is touchdown
# within 0.1 m of the pad centre, below 0.5 m/s and 15 deg of tilt.
name: directional_landing
include: [sim, uav, estimate, lidar, perception, planners, task, mpc, ugv_driver, ugv_slow]
sim:
  duration_s: 30.0
task:
  type: directional_landing
initial:
  uav_p_NB_N: [-1.5, 0.0, 1.0]      # at the approach point
perception:
  filter_ugv_body: true             # the deck is the target, not an obstacle
uav_controller:
  type: mpc
ugv_driver:
  type: open_loop
  open_loop:
    interpolation: linear
    commands:                       # [t (s), v (m/s), omega (rad/s)]
      - [0.0, 0.0, 0.0]
      - [2.0, 0.0, 0.5]
      - [8.0, 0.3, 0.5]
      - [30.0, 0.3, 0.5]
