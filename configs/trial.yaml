# One trial of the paper's comparison (Sec. V-C): the UGV drives to a random goal through the
# 26 x 20 x 3 m forest (the pillar count comes from a forest_* set), the UAV flies the task relative
# to it with a planner and CoNi-MPC, and the trial succeeds when the UGV arrives with the UAV never
# within 0.1 m of an obstacle (sim.collision_clearance_m). Only the trial's own keys: include it
# last, after the base sets, a forest_* set and ugv_slow or ugv_fast (which would reset them).
sim:
  duration_s: 120.0                   # timeout (s): the longest random-goal paths take ~70 s at 0.5 m/s
world:
  random_forest:
    keep_out: [[0.0, 0.0, 3.0]]       # [x, y, radius] (m): pillar-free disc around both robots' start
initial:
  uav_p_NB_N: [1.0, 0.0, 0.5]         # the leader-following point: the UAV starts on its task
ugv_driver:
  type: random_goal
uav_controller:
  type: mpc
