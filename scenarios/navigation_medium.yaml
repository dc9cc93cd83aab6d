# World-frame navigation, the paper's degenerate case: the UGV stands still at the map's west edge,
# so N = [(0, 0, g); 0; 0] up to IMU noise and Eq. (1) is the world-frame model; the UAV flies
# 23 m east through the medium forest to (23, 0, 0.5) in N with CoNi-OA + CoNi-MPC.
name: navigation_medium
include: [sim, uav, estimate, lidar, perception, planners, task, mpc, ugv_driver, forest_medium, ugv_slow]
sim:
  duration_s: 60.0
world:
  random_forest:
    keep_out: [[-12.0, 0.0, 2.0], [11.0, 0.0, 1.5]]   # the start and the goal (m, W)
initial:
  ugv_xy_W_m: [-12.0, 0.0]
  uav_p_NB_N: [1.0, 0.0, 0.5]
task:
  type: navigation
  point_N: [23.0, 0.0, 0.5]
planner:
  coni_oa:                          # the calibrated field (docs/coni_oa.md): the values tuned for the
    w_max: 6.39                     # relative tasks (results/tuning/) stall here (seed 1: 4.7 m, then a
    k_p: 3.0                        # timeout), the field reversing too far from the pillars
uav_controller:
  type: mpc
ugv_driver:
  type: open_loop                   # at rest
