# conisim resolved scenario: every key with its value; runs as it is.
name: "leader_following_sparse"
sim:
  duration_s: 120.0  # s
  physics_rate_hz: 1000.0  # Hz
  control_rate_hz: 100.0  # Hz
  ugv_control_rate_hz: 50.0  # Hz
  record_rate_hz: 100.0  # Hz
  record_lidar_every: 10
  seed: 1
  gravity_mps2: 9.81  # m/s^2
  max_relative_distance_m: 100.0  # m
  collision_clearance_m: 0.1  # m
  control_latency_s: 0.0  # s
  end_on_contact: true
  collision_reference: sphere
  success_tracking_rmse_below_m: 0.0  # m
  tracking_transient_s: 5.0  # s
uav:
  mass_kg: 0.974  # kg
  inertia_kgm2: [0.0049, 0.0049, 0.0088]  # kg m^2
  arm_length_m: 0.125  # m
  thrust_to_weight: 2.78
  rotor_thrust_coeff: 2e-06  # N s^2/rad^2
  rotor_torque_ratio_m: 0.016  # m
  motor_time_constant_s: 0.033  # s
  min_rotor_thrust_N: 0.0  # N
  rotor_drag_per_mass: [0.3, 0.3, 0.0]  # 1/s
  collision_radius_m: 0.2  # m
  rate_loop:
    rate_hz: 1000.0  # Hz
    kp: [70.0, 70.0, 35.0]  # 1/s
    ki: [0.0, 0.0, 0.0]  # 1/s^2
    kd: [1.6, 1.6, 0.8]
    integral_limit_rad: 0.5  # rad
ugv:
  body_size_m: [0.6, 0.45, 0.3]  # m
  frame_height_m: 0.3  # m
  v_max_mps: 0.5  # m/s
  omega_max_radps: 0.5  # rad/s
  a_max_mps2: 1.0  # m/s^2
  alpha_max_radps2: 2.0  # rad/s^2
  velocity_time_constant_s: 0.2  # s
  yaw_rate_time_constant_s: 0.1  # s
  imu:
    rate_hz: 200.0  # Hz
    accel_noise_sigma_mps2: 0.02  # m/s^2
    gyro_noise_sigma_radps: 0.002  # rad/s
    accel_bias_mps2: [0.0, 0.0, 0.0]  # m/s^2
    gyro_bias_radps: [0.0, 0.0, 0.0]  # rad/s
    accel_bias_walk: 0.0  # m/s^2/sqrt(s)
    gyro_bias_walk: 0.0  # rad/s/sqrt(s)
    beta_mode: zero
    beta_filter_time_constant_s: 0.05  # s
  odometry:
    rate_hz: 50.0  # Hz
    speed_noise_sigma_mps: 0.0316  # m/s
    yaw_rate_noise_sigma_radps: 0.173  # rad/s
    speed_bias_mps: 0.0  # m/s
    yaw_rate_bias_radps: 0.0  # rad/s
    speed_scale_error: 0.0
    yaw_rate_scale_error: 0.0
    latency_s: 0.02  # s
estimate:
  position_sigma_m: 0.001  # m
  velocity_sigma_mps: 0.01  # m/s
  attitude_sigma_deg: 0.1  # deg
world:
  source: random_forest
  random_forest:
    size_xy_m: [26.0, 20.0]  # m
    centre_xy_m: [0.0, 0.0]  # m
    height_m: 3.0  # m
    pillars: 100
    diameter_base_m: [0.5, 0.7]  # m
    diameter_scale: [0.5, 1.5]
    min_centre_spacing_m: 0.8  # m
    full_height: true
    top_range_m: [1.0, 3.0]  # m
    keep_out:   # [x, y, radius] m
      - [0.0, 0.0, 3.0]
    rings: 0
    ring_centre_z_m: [1.0, 2.0]  # m
    ring_semi_axis_m: [0.5, 0.9]  # m
    ring_tube_radius_m: 0.05  # m
    max_attempts: 200000
  primitives:
    cylinders: []  # [x, y, z_lo, z_hi, r] m
    boxes: []  # [cx, cy, cz, sx, sy, sz] m, yaw deg
    spheres: []  # [x, y, z, r] m
    rings: []  # [cx, cy, cz] m, yaw deg, [a, b, tube r] m
    capsules: []  # [ax, ay, az, bx, by, bz, r] m
  octomap_file: ""
  ground_in_lidar: false
  ring_segments: 24
  moving_cylinders: []  # [x, y, z_lo, z_hi, r] m, [vx, vy] m/s
lidar:
  enabled: true
  pattern:
    type: livox_synthetic
    point_rate_hz: 200000.0  # Hz
    elevation_min_deg: -7.0  # deg
    elevation_max_deg: 52.0  # deg
    azimuth_rate_hz: 182.3  # Hz
    elevation_sweep_hz: 9.7  # Hz
    csv_file: ""
    channels: 16
    channel_elevation_min_deg: -15.0  # deg
    channel_elevation_max_deg: 15.0  # deg
    azimuth_resolution_deg: 0.2  # deg
    spin_rate_hz: 10.0  # Hz
  frame_rate_hz: 10.0  # Hz
  min_range_m: 0.1  # m
  max_range_m: 40.0  # m
  range_noise_sigma_m: 0.02  # m
  angular_noise_sigma_deg: 0.15  # deg
  dropout_probability: 0.0
  mount_xyz_B_m: [0.0, 0.0, -0.08]  # m
  mount_rpy_B_deg: [180.0, 0.0, 0.0]  # deg
  backend: auto
  grid_cell_m: 1.0  # m
  record_truth: false
perception:
  voxel_size_m: 0.1  # m
  self_filter_radius_m: 0.15  # m
  filter_ugv_body: true
  ugv_filter_margin_m: 0.05  # m
  deskew: false
planner:
  type: coni_oa
  on_failure: end_trial
  coni_oa:
    d_scal_m: 0.1122  # m
    power_s: 2.0
    robot_radius_m: 0.2  # m
    w_max: 3.0
    min_distance_m: 0.001  # m
    k_p: 5.0  # 1/s
    tail_power_c: 2.0
    theta_low_deg: 30.0  # deg
    horizon: 20
    dt_s: 0.1  # s
    task_feedforward: true
    escape_speed_mps: 0.0  # m/s
    escape_onset: 1.0
    planar: true
    speed_cap_mps: 1.0  # m/s
    paper_form: false
  coni_oa_dynamic:
    omega_source: imu
    velocity_part: approach
    predict_cloud_motion: true
    speed_cap_mps: 0.0  # m/s
    max_speed_mps: 0.0  # m/s
  reference:
    horizon: 20
    dt_s: 0.1  # s
    theta_low_deg: 30.0  # deg
  grid_map:
    resolution_m: 0.1  # m
    inflation_m: 0.3  # m
    half_extent_xy_m: 8.0  # m
    z_min_m: -0.1  # m
    z_max_m: 2.5  # m
    planar: true
  ego_planner:
    max_vel_mps: 2.0  # m/s
    max_acc_mps2: 3.0  # m/s^2
    planning_horizon_m: 7.5  # m
    ctrl_pt_dist_m: 0.4  # m
    clearance_m: 0.5  # m
    lambda_smooth: 1.0
    lambda_collision: 0.5
    lambda_feasibility: 0.1
    feasibility_tolerance: 0.05
    replan_period_s: 1.0  # s
    no_replan_distance_m: 1.0  # m
    emergency_time_s: 1.0  # s
    goal_replan_distance_m: 0.3  # m
    deviation_replan_m: 0.5  # m
    max_rebounds: 20
    max_iterations: 200
    astar_max_expansions: 100000
  vo:
    neighbor_dist_m: 3.0  # m
    max_neighbors: 100
    time_horizon_s: 2.0  # s
    robot_radius_m: 0.3  # m
    obstacle_radius_m: 0.05  # m
    max_speed_mps: 2.0  # m/s
    max_accel_mps2: 3.0  # m/s^2
    k_p: 3.0  # 1/s
    association_radius_m: 0.5  # m
    velocity_filter: 0.2
    max_obstacle_speed_mps: 3.0  # m/s
    max_obstacle_accel_mps2: 3.0  # m/s^2
    obstacle_velocity: filtered
    planar: true
    samples: 250
    safety_factor: 1.0  # m
  avo:
    neighbor_dist_m: 3.0  # m
    max_neighbors: 100
    time_horizon_s: 1.0  # s
    robot_radius_m: 0.3  # m
    obstacle_radius_m: 0.05  # m
    max_speed_mps: 2.0  # m/s
    max_accel_mps2: 3.0  # m/s^2
    k_p: 3.0  # 1/s
    association_radius_m: 0.5  # m
    velocity_filter: 0.2
    max_obstacle_speed_mps: 3.0  # m/s
    max_obstacle_accel_mps2: 3.0  # m/s^2
    obstacle_velocity: filtered
    planar: true
    delta_s: 0.2  # s
    time_samples: 16
  python:
    module: ""
    callable: "plan"
    path: ""
  plugin:
    library: ""
    name: ""
    sha256: ""
    params:
initial:
  uav_p_NB_N: [1.0, 0.0, 0.5]  # m
  uav_v_NB_N: [0.0, 0.0, 0.0]  # m/s
  uav_rpy_NB_deg: [0.0, 0.0, 0.0]  # deg
  uav_rotors_at_hover: true
  ugv_xy_W_m: [0.0, 0.0]  # m
  ugv_yaw_deg: 0.0  # deg
  ugv_speed_mps: 0.0  # m/s
  ugv_yaw_rate_radps: 0.0  # rad/s
task:
  type: leader_following
  point_N: [1.0, 0.0, 0.5]  # m
  centre_N: [1.0, 0.0, 0.5]  # m
  radius_m: 1.0  # m
  omega_radps: 0.5  # rad/s
  phase_deg: 0.0  # deg
  approach_azimuth_deg: 180.0  # deg
  approach_distance_m: 1.5  # m
  approach_height_m: 1.0  # m
  approach_hold_s: 3.0  # s
  approach_speed_mps: 0.3  # m/s
  descent_speed_mps: 0.3  # m/s
  touchdown_target_z_m: -0.1  # m
  pad_tolerance_m: 0.1  # m
  max_touchdown_speed_mps: 0.5  # m/s
  max_touchdown_tilt_deg: 15.0  # deg
  goal_tolerance_m: 0.3  # m
uav_controller:
  type: mpc
  open_loop:
    interpolation: hold
    commands:   # [s, ...]
      - [0.0, 9.81, 0.0, 0.0, 0.0]
  budget_s: 0.0  # s
  mpc:
    horizon: 20
    dt_s: 0.1  # s
    Q_p: [500.0, 500.0, 500.0]  # 1/m^2
    Q_v: [10.0, 10.0, 10.0]  # s^2/m^2
    Q_q: [50.0, 50.0, 50.0, 50.0]
    R: [1.0, 10.0, 10.0, 10.0]
    Q_final_p: [500.0, 500.0, 500.0]  # 1/m^2
    Q_final_v: [10.0, 10.0, 10.0]  # s^2/m^2
    Q_final_q: [50.0, 50.0, 50.0, 50.0]
    thrust_min_mps2: 2.0  # m/s^2
    thrust_max_mps2: 20.0  # m/s^2
    rate_rp_max_radps: 3.14  # rad/s
    rate_yaw_max_radps: 3.14  # rad/s
    vz_max_mps: 1.0  # m/s
    vz_bound: soft
    vz_soft_weight: 100000.0  # s^2/m^2
    use_beta: false
    hessian: gauss_newton
    shift_warm_start: false
    fast_ipopt_clock: true
    keep_freed_memory: true
    inject_failure_every: 0
    linear_solver: dense
    ipopt:
      tol: 0.0001
      acceptable_tol: 0.001
      acceptable_iter: 1
      max_iter: 3
      cold_max_iter: 100
      mu_strategy: monotone
      mu_init: 1e-06
      warm_start_init_point: true
      warm_start_push: 1e-09
      mumps_scaling: 0
      mumps_permuting_scaling: 0
      mumps_pivtol: 0.0
      min_refinement_steps: 0
      mumps_mem_percent: 1000  # %
      print_level: 0
  plugin:
    library: ""
    name: ""
    sha256: ""
    params:
ugv_driver:
  type: random_goal
  open_loop:
    interpolation: hold
    commands:   # [s, ...]
      - [0.0, 0.0, 0.0]
  random_goal:
    area_xy_m: [-12.0, 12.0, -9.0, 9.0]  # m
    min_goal_distance_m: 8.0  # m
    grid_resolution_m: 0.1  # m
    inflation_margin_m: 0.15  # m
    grid_margin_m: 2.0  # m
    lookahead_m: 0.8  # m
    goal_tolerance_m: 0.3  # m
    turn_in_place_deg: 60.0  # deg
    max_goal_draws: 1000
    speed_profile: constant
    lateral_accel_max_mps2: 1.0  # m/s^2
    curvature_window_m: 0.5  # m
faults:
  point_nonfinite_probability: 0.0
  empty_frame_probability: 0.0
  lidar_blackouts_s: []  # [start, duration] s
  imu_nonfinite_probability: 0.0
  imu_spike_probability: 0.0
  imu_spike_mps2: 30.0  # m/s^2
  odometry_dropout_probability: 0.0
  odometry_spike_probability: 0.0
  odometry_spike_mps: 2.0  # m/s
