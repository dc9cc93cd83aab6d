# The UAV's LiDAR (LidarParams): a Livox Mid-360 by default. Figures from Livox's datasheet:
# 360 x (-7, +52) deg, 200,000 points/s, 10 Hz, 40 m at 10 % reflectivity, 0.1 m blind zone,
# range precision <= 2 cm (1 sigma), angular precision < 0.15 deg.
lidar:
  enabled: true
  pattern:
    type: livox_synthetic             # livox_synthetic | csv | spinning (docs/lidar.md)
    point_rate_hz: 200000.0           # rays per second (Hz)
    elevation_min_deg: -7.0           # FOV bottom (deg)
    elevation_max_deg: 52.0           # FOV top (deg)
    azimuth_rate_hz: 182.3            # beam-head revolutions per second (Hz), as in Livox's pattern file
    elevation_sweep_hz: 9.7           # elevation sweeps per second (Hz); not a divisor of the frame rate
    csv_file: ""                      # type csv: a Livox scan-mode file (time, azimuth, zenith)
    channels: 16                      # type spinning: number of channels
    channel_elevation_min_deg: -15.0  # (deg)
    channel_elevation_max_deg: 15.0   # (deg)
    azimuth_resolution_deg: 0.2       # (deg)
    spin_rate_hz: 10.0                # (Hz)
  frame_rate_hz: 10.0                 # (Hz)
  min_range_m: 0.1                    # blind zone (m)
  max_range_m: 40.0                   # (m)
  range_noise_sigma_m: 0.02           # (m)
  angular_noise_sigma_deg: 0.15       # per axis (deg)
  dropout_probability: 0.0            # (-)
  # Inverted under the frame (FOV -52..+7 deg), as on many Mid-360 quadrotors; the paper does not
  # say. Upright (+0.08 m, [0, 0, 0]) most returns lie above the UAV, r (Eq. 5) points down and
  # CoNi-OA's trajectories sink: 8/10 ground contacts in leader_following_dense (docs/trial.md).
  mount_xyz_B_m: [0.0, 0.0, -0.08]    # sensor origin in B (m)
  mount_rpy_B_deg: [180.0, 0.0, 0.0]  # Z-Y-X (deg); [0, 0, 0] is upright
  backend: auto                       # auto | analytic | octomap
  grid_cell_m: 1.0                    # analytic tracer's x-y grid cell (m)
  record_truth: false                 # keep true hit points and obstacle ids per return (tests, exports)
