# Orbit flight (paper Sec. V-C): r = 1 m at 0.5 rad/s about (1, 0, 0.5) in N around a slow UGV driving to a random goal; dense forest; CoNi-OA + CoNi-MPC.
name: orbit_dense
include: [sim, uav, estimate, lidar, perception, planners, task, mpc, ugv_driver, forest_dense, ugv_slow, trial]
task:
  type: orbit
