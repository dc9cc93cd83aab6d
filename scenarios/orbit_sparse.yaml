# Orbit flight (paper Sec. V-C): r = 1 m at 0.5 rad/s about (1, 0, 0.5) in N around a slow UGV driving to a random goal; sparse forest; CoNi-OA + CoNi-MPC.
name: orbit_sparse
include: [sim, uav, estimate, lidar, perception, planners, task, mpc, ugv_driver, forest_sparse, ugv_slow, trial]
task:
  type: orbit
