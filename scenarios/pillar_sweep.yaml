# A pillar sweeping through the held point at the fast UGV's speed: the UGV drives straight along
# W's x axis at 1.5 m/s past one pillar (radius 0.25 m at (10, 0.9)); the leader-following point
# (1, 0.8, 0.5) in N passes 0.1 m off its axis, so in N the pillar comes at the UAV at 1.5 m/s.
# The UGV's own box passes it 0.43 m to the side. CoNi-OA (published or with conisim's planar
# field and feed-forward) sees v_init ~ 0 at its goal, so M v_init ~ 0 and the UAV is carried into
# the pillar; coni_oa_dynamic modulates the velocity relative to the pillar, whose velocity in N it
# takes from the UGV's odometry, and moves with it (docs/coni_oa_dynamic.md, test
# SimulationTask.APillarSweepingThroughTheHeldPointIsAvoidedOnlyWithTheObstacleVelocity).
name: pillar_sweep
include: [sim, uav, estimate, lidar, perception, planners, task, mpc, ugv_fast]
sim:
  duration_s: 12.0
world:
  source: primitives
  primitives:
    cylinders: [[10.0, 0.9, 0.0, 3.0, 0.25]]  # [x, y, z_lo, z_hi, radius] (m, W)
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
      - [1.0, 1.5, 0.0]
      - [12.0, 1.5, 0.0]
uav_controller:
  type: mpc
planner:
  type: coni_oa_dynamic
