# Issue 21: how good must the UGV's odometry be for coni_oa_dynamic? Success in one of Table I's
# fast cells (orbit, 100 pillars, UGV at 1.5 m/s) against the odometry's noise and scale error,
# one key set away from the defaults (configs/ugv.yaml, Husky's diff_drive_controller) at a time.
# The variant axis is paired and the other axes are Table I's with one level each, so trial k of
# every variant flies Table I's trial k of this cell (the same map, UGV run and noise streams):
# the default variant is the trial of the Table I run with `velocity_part: approach`, bit for bit.
# The twin file holds the other cell (coni_oa_dynamic_odometry_*.yaml); results and the table:
# results/coni_oa_dynamic_odometry/README.md.
#
# Variants:
#   default          Husky's odometry: sigma 0.0316 m/s on v_x and v_y, 50 Hz, 20 ms
#   noise_0          no noise at all
#   noise_x3/x10/x30 sigma x3, x10, x30 (0.095, 0.316, 0.95 m/s per sample; the yaw-rate sigma
#                    scales too, but it is unused: Omega comes from the IMU, omega_source: imu)
#   scale_m90        v_x measured 90 % low: little more than the IMU's Omega (the field of a UGV
#                    thought to be nearly at rest; the range of the key is (-1, 10))
#   scale_m50/m20    v_x measured 50 % / 20 % low
#   scale_p20/p50    v_x measured 20 % / 50 % high
campaign:
  name: coni_oa_dynamic_odometry_of100fast
  base: leader_following_sparse.yaml
  seed: 2025
  trials: 50
  set: [planner.coni_oa_dynamic.velocity_part=approach]   # Table I measures both parts (docs/coni_oa_dynamic.md)
  matrix:
    - axis: planner
      paired: true
      key: planner.type
      values: [coni_oa_dynamic]
    - axis: task
      levels:
        orbit: [task.type=orbit]
    - axis: obstacles
      key: world.random_forest.pillars
      values: [100]
    - axis: speed
      levels:
        fast: [ugv.v_max_mps=1.5, ugv.omega_max_radps=1.5]
    - axis: variant
      paired: true
      levels:
        default: []
        noise_0: [ugv.odometry.speed_noise_sigma_mps=0.0, ugv.odometry.yaw_rate_noise_sigma_radps=0.0]
        noise_x3: [ugv.odometry.speed_noise_sigma_mps=0.0948, ugv.odometry.yaw_rate_noise_sigma_radps=0.519]
        noise_x10: [ugv.odometry.speed_noise_sigma_mps=0.316, ugv.odometry.yaw_rate_noise_sigma_radps=1.73]
        noise_x30: [ugv.odometry.speed_noise_sigma_mps=0.948, ugv.odometry.yaw_rate_noise_sigma_radps=5.19]
        scale_m90: [ugv.odometry.speed_scale_error=-0.9]
        scale_m50: [ugv.odometry.speed_scale_error=-0.5]
        scale_m20: [ugv.odometry.speed_scale_error=-0.2]
        scale_p20: [ugv.odometry.speed_scale_error=0.2]
        scale_p50: [ugv.odometry.speed_scale_error=0.5]
