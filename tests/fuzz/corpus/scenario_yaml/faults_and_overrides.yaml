name: fuzz_seed
include: [sim, uav, estimate, lidar, perception, planners, task, mpc, ugv_driver, forest_sparse, ugv_fast, trial]
sim:
  duration_s: 3
  seed: 42
faults:
  point_nonfinite_probability: 0.01
  empty_frame_probability: 0.1
  lidar_blackouts_s: [[1.0, 0.5], [2.0, 0.1]]
  imu_spike_probability: 0.02
planner:
  type: vo
world:
  source: primitives
  primitives:
    cylinders: [[3, 0, 0, 2, 0.3]]
    boxes: [[5, 1, 1, 1, 1, 2, 30]]
