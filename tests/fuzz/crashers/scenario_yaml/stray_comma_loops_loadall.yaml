, task, mpc]
sim:
  duration_s: 15.0
task:
  type: leader_following
initial:
  uav_p_NB_N: [0.0, -1.0, 1.0]      # 1.6 m off the point
ugv_driver:
  type: open_loop
  open_loop:
    intErpolation: linear
    commands:                       # [t (s), v (m/s), omega (rad/s)]
      - [0.0, 0.0, 0.0]
      - [2.0, 0.0, 0.5]
      - [6.0, 0.5, 0.5]
      - [12.0, 0.5, 0.5]
      - [15.0, 0.0, 0.0]
uav_controllœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœœer:
  type: mpc
planner:
  type: none                        # the NMPC tracks the task's own reference (no obstacles here)
lidar:
  enabled: false
