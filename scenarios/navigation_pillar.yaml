# World-frame mode with one obstacle: the UGV stands still (N is inertial up to IMU noise) and a
# pillar (radius 0.25 m) stands on the straight line from the UAV's start (1, 0, 0.5) to its goal
# (8, 0, 0.5) in N. The smallest avoidance problem every planner must solve (tests
# Baselines*.FlyPastAPillarOnTheirPath); pick one with --set planner.type=NAME.
name: navigation_pillar
include: [sim, uav, estimate, lidar, perception, planners, task, mpc, ugv_slow]
sim:
  duration_s: 20.0
world:
  source: primitives
  primitives:
    cylinders: [[4.5, 0.0, 0.0, 3.0, 0.25]]   # [x, y, z_lo, z_hi, radius] (m, W); the UGV is at (0, 0)
initial:
  uav_p_NB_N: [1.0, 0.0, 0.5]
task:
  type: navigation
  point_N: [8.0, 0.0, 0.5]
uav_controller:
  type: mpc
ugv_driver:
  type: open_loop                   # at rest
