# Leader-following (paper Sec. V-C): hold (1, 0, 0.5) in N behind a slow UGV driving to a random goal; medium forest; CoNi-OA + CoNi-MPC.
name: leader_following_medium
include: [sim, uav, estimate, lidar, perception, planners, task, mpc, ugv_driver, forest_medium, ugv_slow, trial]
task:
  type: leader_following
