# The ground robot (UgvParams), its IMU (ImuParams) and its wheel odometry (OdometryParams). Speed limits are the paper's slow class;
# include ugv_fast after this file for the fast one.
ugv:
  body_size_m: [0.60, 0.45, 0.30]   # box length, width, height (m); the box is an obstacle and the deck
  frame_height_m: 0.30              # N's origin, the deck top centre, above the ground (m)
  v_max_mps: 0.5                    # |forward speed| (m/s), paper's slow class
  omega_max_radps: 0.5              # |yaw rate| (rad/s), paper's slow class
  a_max_mps2: 1.0                   # |forward acceleration| (m/s^2)
  alpha_max_radps2: 2.0             # |yaw acceleration| (rad/s^2)
  velocity_time_constant_s: 0.2     # speed tracking lag (s)
  yaw_rate_time_constant_s: 0.1     # yaw-rate tracking lag (s)
  imu:                              # at N's origin, axes of N
    rate_hz: 200.0                  # (Hz)
    accel_noise_sigma_mps2: 0.02    # white noise per sample (m/s^2)
    gyro_noise_sigma_radps: 0.002   # white noise per sample (rad/s)
    accel_bias_mps2: [0.0, 0.0, 0.0]
    gyro_bias_radps: [0.0, 0.0, 0.0]
    accel_bias_walk: 0.0            # (m/s^2/sqrt(s))
    gyro_bias_walk: 0.0             # (rad/s/sqrt(s))
    beta_mode: zero                 # zero (the paper: beta = 0) | finite_difference
    beta_filter_time_constant_s: 0.05  # low-pass on the differenced rate when finite_difference (s)
  odometry:                         # N's twist from the wheels, shared with the UAV like the IMU
    rate_hz: 50.0                   # (Hz), diff_drive_controller's publish_rate on Clearpath's Husky
    speed_noise_sigma_mps: 0.0316   # per sample on v_x and v_y (m/s): Husky's twist covariance 0.001
    yaw_rate_noise_sigma_radps: 0.173  # per sample (rad/s): Husky's twist covariance 0.03
    speed_bias_mps: 0.0             # (m/s)
    yaw_rate_bias_radps: 0.0        # (rad/s)
    speed_scale_error: 0.0          # v_x measured = (1 + e) v_x (wheel radius error)
    yaw_rate_scale_error: 0.0       # omega_z measured = (1 + e) omega_z (effective wheelbase error)
    latency_s: 0.02                 # measurement to the UAV stack (s): one period at 50 Hz
