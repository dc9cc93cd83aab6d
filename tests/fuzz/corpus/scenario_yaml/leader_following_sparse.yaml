# Leader-following (paper Sec. V-C): hold (1, 0, 0.5) in N behind a slow UGV driving to a random goal; sparse forest; CoNi-OA + CoNi-MPC.
name: leader_following_sparse
include: [sim, uav, estimate, lidar, perception, planners, task, mpc, ugv_driver, forest_sparse, ugv_slow, trial]
task:
  type: leader_following
