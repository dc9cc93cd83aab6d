# The limit of any field built from N's own twist: a pillar that moves in the world. The UGV stands
# still; a pillar (radius 0.25 m) crosses the held point (1, 0.8, 0.5) in N at 1.5 m/s, starting
# 8 m ahead of it, 0.1 m off its axis. Every point of the cloud gets the static-world velocity
# -(v_N + Omega x xi_o) = 0, so coni_oa_dynamic is CoNi-OA here: neither knows the pillar moves
# (docs/coni_oa_dynamic.md, "Moving obstacles").
name: pillar_moving
include: [sim, uav, estimate, lidar, perception, planners, task, mpc, ugv_slow]
sim:
  duration_s: 10.0
world:
  source: none
  moving_cylinders: [[9.0, 0.9, 0.0, 3.0, 0.25, -1.5, 0.0]]  # [x, y, z_lo, z_hi, r] (m), [vx, vy] (m/s), W at t = 0
initial:
  uav_p_NB_N: [1.0, 0.8, 0.5]
task:
  type: leader_following
  point_N: [1.0, 0.8, 0.5]
ugv_driver:
  type: open_loop
  open_loop:
    commands: [[0.0, 0.0, 0.0]]       # at rest
uav_controller:
  type: mpc
planner:
  type: coni_oa_dynamic
