# CoNi-MPC alone: hold the paper's leader-following point (1, 0, 0.5) in N while the UGV spins up
# to 0.5 rad/s and drives an accelerating curve; no obstacles, no LiDAR.
name: mpc_hover
include: [sim, uav, ugv_slow, estimate, task, mpc]
sim:
  duration_s: 15.0
task:
  type: leader_following
initial:
  uav_p_NB_N: [0.0, -1.0, 1.0]      # 1.6 m off the point
ugv_driver:
  type: open_loop
  open_loop:
    interpolation: linear
    commands:                       # [t (s), v (m/s), omega (rad/s)]
      - [0.0, 0.0, 0.0]
      - [2.0, 0.0, 0.5]
      - [6.0, 0.5, 0.5]
      - [12.0, 0.5, 0.5]
      - [15.0, 0.0, 0.0]
uav_controller:
  type: mpc
planner:
  type: none                        # the NMPC tracks the task's own reference (no obstacles here)
lidar:
  enabled: false
