# CoNi-MPC alone: no obstacles, no LiDAR. The UAV orbits (r = 1 m, 0.5 rad/s, the paper's
# simulation) relative to a UGV that accelerates, turns at 0.5 rad/s and brakes, so the NMPC
# must use the non-inertial terms of Eq. (1) it receives from the UGV's IMU.
name: mpc_orbit
include: [sim, uav, ugv_slow, estimate, task, mpc]
sim:
  duration_s: 20.0
task:
  type: orbit
initial:
  uav_p_NB_N: [1.0, 0.0, 0.5]       # the orbit's centre: a 1 m transient onto the circle
ugv_driver:
  type: open_loop
  open_loop:
    interpolation: linear
    commands:                       # [t (s), v (m/s), omega (rad/s)]
      - [0.0, 0.0, 0.0]
      - [3.0, 0.5, 0.0]
      - [6.0, 0.5, 0.5]
      - [14.0, 0.5, 0.5]
      - [17.0, 0.3, -0.3]
      - [20.0, 0.0, 0.0]
uav_controller:
  type: mpc
planner:
  type: none                        # the NMPC tracks the task's own reference (no obstacles here)
lidar:
  enabled: false
