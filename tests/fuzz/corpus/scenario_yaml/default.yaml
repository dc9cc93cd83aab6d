# The default scenario: one trial of the paper's comparison. Leader-following at (1, 0, 0.5) in
# the slow UGV's frame while it drives to a random goal through the medium forest (150 pillars);
# CoNi-OA plans on single LiDAR frames in N, CoNi-MPC tracks. The same as leader_following_medium.
# Other planners: --set planner.type=...; fast UGV: include ugv_fast (see leader_following_*.yaml).
name: default
include: [sim, uav, estimate, lidar, perception, planners, task, mpc, ugv_driver, forest_medium, ugv_slow, trial]
task:
  type: leader_following
