# Scheduler rates and constants (SimOptions). Every rate must divide physics_rate_hz.
sim:
  duration_s: 10.0            # simulated time (s)
  physics_rate_hz: 1000.0     # RK4 step of both robots (Hz)
  control_rate_hz: 100.0      # UAV stack: planner + controller (Hz); the paper runs CoNi-MPC at >= 100 Hz
  ugv_control_rate_hz: 50.0   # UGV driver (Hz)
  record_rate_hz: 100.0       # output time-series rate (Hz)
  record_lidar_every: 10      # store every k-th LiDAR frame the UAV stack received, points in N (0 = none)
  seed: 1                     # run seed; the noise streams imu_noise, estimate_noise derive from it
  gravity_mps2: 9.81          # (m/s^2)
  max_relative_distance_m: 100.0  # the run ends as `diverged` when the UAV is this far from the UGV (m)
  collision_clearance_m: 0.1      # UAV sphere nearer than this to an obstacle / the UGV body: collision (m) (paper: 0.1)
  control_latency_s: 0.0          # delay from a control tick to its command reaching the rate loop (s)
  end_on_contact: true            # collision, UGV collision and ground contact end the run (false: dynamics checks)
  collision_reference: sphere     # sphere | centre: the paper's "within 0.1 m of any obstacle", measured from the UAV's
                                  # collision sphere (centre within radius + 0.1 m) or its centre (docs/fidelity.md)
  success_tracking_rmse_below_m: 0.0  # a success also needs the tracking RMSE below this (m); 0: off (the paper)
