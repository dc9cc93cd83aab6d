# Avoidance in the loop, in its plainest form: the UGV drives straight along W's x axis at 0.5 m/s
# past one pillar (radius 0.25 m at (6, 0.9)); the leader-following point (1, 0.8, 0.5) in N sweeps
# through it (0.1 m off its axis), the UGV's own box passes it 0.45 m to the side. With
# `planner.type: none` the UAV is carried into the pillar, and with CoNi-OA as published too: at a
# goal at rest v_init = 0, so the modulation has nothing to turn. conisim's escape term
# (planner.coni_oa.escape_speed_mps, docs/coni_oa.md) gets it out of the way
# (test SimulationTask.APillarOnTheTaskPathIsAvoidedOnlyWithAPlanner).
name: pillar_on_path
include: [sim, uav, estimate, lidar, perception, planners, task, mpc, ugv_slow]
sim:
  duration_s: 20.0
world:
  source: primitives
  primitives:
    cylinders: [[6.0, 0.9, 0.0, 3.0, 0.25]]   # [x, y, z_lo, z_hi, radius] (m, W)
initial:
  uav_p_NB_N: [1.0, 0.8, 0.5]
task:
  type: leader_following
  point_N: [1.0, 0.8, 0.5]
ugv_driver:
  type: open_loop
  open_loop:
    interpolation: linear
    commands:                         # [t (s), v (m/s), omega (rad/s)]
      - [0.0, 0.0, 0.0]
      - [1.0, 0.5, 0.0]
      - [20.0, 0.5, 0.0]
uav_controller:
  type: mpc
planner:
  coni_oa:
    escape_speed_mps: 6.0             # 0: the published field (saturates bound() from 1/6 of the fade)
    planar: false                     # the 3D field with its calibration: minimum clearance here
    d_scal_m: 0.1285                  # 0.29-0.43 m for pillar offsets 0.1-0.3 m; with the planar default
    w_max: 4.88                       # 0.1-0.2 m or a collision, by onset and speed (docs/coni_oa.md)
