# Fault injection (FaultParams, docs/robustness.md): corrupts what the UAV stack receives, on its
# own random stream ("faults"), so a fault never changes the map, the UGV or other noise. All off.
# Solver failures: uav_controller.mpc.inject_failure_every; an unreachable UGV goal: ugv_driver.
faults:
  point_nonfinite_probability: 0.0    # per LiDAR point: a coordinate becomes NaN, +Inf or -Inf
  empty_frame_probability: 0.0        # per LiDAR frame: it arrives with no points
  lidar_blackouts_s: []               # rows [start, duration] (s): frames ending inside arrive empty
  imu_nonfinite_probability: 0.0      # per IMU sample the stack reads: a component becomes NaN or Inf
  imu_spike_probability: 0.0          # per IMU sample: a_IMU gets a spike in a random direction
  imu_spike_mps2: 30.0                # spike magnitude (m/s^2)
  odometry_dropout_probability: 0.0   # per UGV odometry sample: it never arrives (the stack keeps the last)
  odometry_spike_probability: 0.0     # per odometry sample: v_x gets +-odometry_spike_mps
  odometry_spike_mps: 2.0             # spike magnitude (m/s): a wheel slipping, an encoder glitch
