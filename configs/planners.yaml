# Local planners (PlannerConfig). coni_oa: the paper's planner; foa_pointmass: the same field with
# a level attitude (ablation of Eq. 15); none: the goal itself, no avoidance; ego_planner, vo, avo:
# the paper's baselines (below).
# Where the paper is silent (docs/coni_oa.md): points inside the robot sphere (D_o <= 0) are
# handled by FOA's floor below; an empty cloud, or r = 0, gives no modulation (M = I, status
# `unmodulated`); every point of the frame enters the sum (no far-point cutoff); the hover input
# uses sim.gravity_mps2; a thrust axis below theta_low is lifted to it, keeping its azimuth.
planner:
  type: coni_oa                       # coni_oa | foa_pointmass | coni_oa_dynamic | none | ego_planner | vo | avo | python | plugin
  on_failure: end_trial               # after a failed plan (a plugin or Python planner that threw or returned an
                                      # unusable plan; built-ins never fail so): end_trial (outcome planner_failed) |
                                      # task_reference (fly the task's own reference) | last_plan (docs/extending.md)
  coni_oa:
    d_scal_m: 0.1122                  # D_scal of Eq. 7 (m): raw weight sum 1 at 1.5 m from a pillar (conisim calibrate)
    power_s: 2.0                      # s of Eq. 7
    robot_radius_m: 0.2               # R of Eq. 7: the UAV's collision sphere (m)
    w_max: 3.0                        # w_max of Eq. 6: tuned (results/tuning: 21 of 40 against 9 at the
                                      # calibrated 6.39, where |r| passes 1 at 0.5 m: lower reverses farther out)
    min_distance_m: 0.001             # D_o floor (FOA: distances shifted so the least is 1e-3 m)
    k_p: 5.0                          # gain of Eq. 13 (1/s); the paper gives none: tuned (results/tuning; 3 before)
    tail_power_c: 2.0                 # c of Eq. 12 (the paper: 2)
    theta_low_deg: 30.0               # lowest elevation of the thrust axis (deg)
    horizon: 20                       # h of Algorithm 2 (the NMPC horizon)
    dt_s: 0.1                         # dt of Algorithm 2 (s)
    # conisim's additions (docs/coni_oa.md, "Beyond the paper"); false / 0 is Eq. 13 as printed.
    task_feedforward: true            # v_init adds the task trajectory's velocity (orbit RMSE 0.16 vs 0.24 m)
    escape_speed_mps: 0.0             # > 0: v_init adds an escape along r (M v = 0 at a goal at rest) (m/s)
    escape_onset: 1.0                 # raw weight sum (Eq. 7) where the escape starts; full at w_max
    planar: true                      # r (Eq. 5) from horizontal offsets: one-sided vertical views of pillars
                                      # bias a 3D r up or down; false: the paper's 3D field (recalibrate:
                                      # d_scal_m 0.1285, w_max 4.88)
  coni_oa_dynamic:                    # beyond the paper (docs/coni_oa_dynamic.md): coni_oa's field and gains,
                                      # modulating the velocity relative to the obstacles, M (v_init - v_obs) + v_obs,
                                      # v_obs from the UGV's odometry: -(v_N + Omega x xi_o) for points fixed in W
    omega_source: imu                 # imu (the gyro, 3D) | odometry (the wheels' yaw rate)
    velocity_part: approach           # approach (v_obs's part towards the UAV along r) | full (M (v_init - v_obs) + v_obs): Table I, docs/coni_oa_dynamic.md
    predict_cloud_motion: true        # the cloud moves with N's twist from its frame's time over the horizon
    speed_cap_mps: 0.0                # bound() of v_init (m/s); 0: coni_oa's (the paper: 1)
    max_speed_mps: 0.0                # clip of the modulated velocity (m/s); 0: none
  # ---- The paper's baselines (docs/baselines.md). They see the same observation as CoNi-OA and
  # plan in N as if it were inertial, as the paper's comparison did.
  reference:                          # the baselines' output: points for the NMPC via Eq. 15's attitude
    horizon: 20                       # points per plan: the NMPC's horizon
    dt_s: 0.1                         # their spacing (s): must equal uav_controller.mpc.dt_s
    theta_low_deg: 30.0               # thrust-axis elevation floor, as CoNi-OA's (deg)
  grid_map:                           # the local grid map of each LiDAR frame (dense voxels; docs/baselines.md)
    resolution_m: 0.1                 # the issue's and Ego-Planner's public grid_map/resolution (m)
    inflation_m: 0.3                  # UAV sphere 0.2 m + the 0.1 m success clearance: a free cell is a
                                      # safe centre (Ego-Planner's public 0.099 inflates a point robot) (m)
    half_extent_xy_m: 8.0             # the map spans x, y +- this about the UAV: past the 7.5 m horizon (m)
    z_min_m: -0.1                     # N's usable z range (m): the ground is at -0.3 (deck 0.3 m up);
    z_max_m: 2.5                      # outside it counts as occupied (Ego-Planner's map bounds)
    planar: true                      # a voxel blocks its column: one frame of the inverted Mid-360 shows
                                      # pillars only below ~+7 deg, free space above is not free (as coni_oa.planar)
  ego_planner:                        # Zhou et al., RA-L 2021; defaults from its public advanced_param.xml
    max_vel_mps: 2.0                  # manager/max_vel (m/s)
    max_acc_mps2: 3.0                 # manager/max_acc (m/s^2)
    planning_horizon_m: 7.5           # fsm/planning_horizon (m)
    ctrl_pt_dist_m: 0.4               # manager/control_points_distance (m)
    clearance_m: 0.5                  # optimization/dist0: s_f of the collision penalty (m)
    lambda_smooth: 1.0                # optimization/lambda_smooth
    lambda_collision: 0.5             # optimization/lambda_collision
    lambda_feasibility: 0.1           # optimization/lambda_feasibility
    feasibility_tolerance: 0.05       # manager/feasibility_tolerance (-)
    replan_period_s: 1.0              # fsm/thresh_replan_time (s)
    no_replan_distance_m: 1.0         # fsm/thresh_no_replan_meter (m)
    emergency_time_s: 1.0             # fsm/emergency_time (s)
    goal_replan_distance_m: 0.3       # conisim: replan when the task goal moved this far from the plan's end (m)
    deviation_replan_m: 0.5           # conisim: replan from the measured state this far off the plan (m)
    max_rebounds: 20                  # conisim: rebound rounds per plan
    max_iterations: 200               # conisim: L-BFGS iterations per round
    astar_max_expansions: 100000      # conisim: A* expansions per search
  vo:                                 # van den Berg, Lin, Manocha, ICRA 2008 (sampling form), passive obstacles
    neighbor_dist_m: 3.0              # obstacles within this of the rollout's reach, 3 + max_speed x 2 s (m)
    max_neighbors: 100                # the nearest this many points (planar: one per 0.1 m x-y column)
    time_horizon_s: 2.0               # collisions later than this are ignored (s): tuned (results/tuning:
                                      # 22 of 40 against 20 at 1 s, 16 at 0.5 s, 19 at 3 s)
    robot_radius_m: 0.3               # UAV sphere 0.2 m + the 0.1 m success clearance (m)
    obstacle_radius_m: 0.05           # a downsampled point stands for a 0.1 m voxel (m)
    max_speed_mps: 2.0                # Ego-Planner's max_vel: one speed limit for every baseline (m/s)
    max_accel_mps2: 3.0               # Ego-Planner's max_acc (m/s^2)
    k_p: 3.0                          # preferred velocity v_task + k_p (goal - p): CoNi-OA's k_p (1/s)
    association_radius_m: 0.5         # nearest neighbour in the previous frame within this (m): 1.5 m/s
                                      # UGV plus its yaw at 1.5 rad/s moves points ~0.3 m per 0.1 s frame
    velocity_filter: 0.2              # weight of the newest difference in a track's v and a: a non-repeating
                                      # scan matches other surface points each frame (noise ~0.5-2 m/s);
                                      # 0.2 against 0.5: leader-following sparse seeds 1-3 RMSE vo 0.05-0.27
                                      # against 0.12-0.16 m, avo 0.24-0.89 against 3.4-5.9 m (docs/baselines.md)
    max_obstacle_speed_mps: 3.0       # |v| clamp (m/s): fast UGV 1.5 m/s plus its yaw seen 1 m away
    max_obstacle_accel_mps2: 3.0      # |a| clamp (m/s^2)
    planar: true                      # points as vertical columns, as coni_oa.planar and grid_map.planar
    samples: 250                      # candidate velocities (the 2008 paper's 250)
    safety_factor: 1.0                # w of the penalty w / t_c + |v_pref - v| (m)
  avo:                                # van den Berg, Snape, Guy, Manocha, ICRA 2011, extended to 3D
    neighbor_dist_m: 3.0
    max_neighbors: 100
    time_horizon_s: 1.0
    robot_radius_m: 0.3
    obstacle_radius_m: 0.05
    max_speed_mps: 2.0
    max_accel_mps2: 3.0
    k_p: 3.0
    association_radius_m: 0.5
    velocity_filter: 0.2
    max_obstacle_speed_mps: 3.0
    max_obstacle_accel_mps2: 3.0
    planar: true
    delta_s: 0.2                      # control time constant delta (s): the reach delta a_max is 0.6 m/s
    time_samples: 16                  # spheres per AVO over (0, time_horizon]
  python:                             # planner.type python (docs/python.md): module.callable(observation) -> reference
    module: ""                        # the module to import, e.g. foa_numpy (examples/foa_numpy.py)
    callable: plan                    # the function in it, called at the planner's rate
    path: ""                          # directories put first on sys.path, ':'-separated (e.g. examples)
    params: {}                        # the planner's own parameters, as obs["params"] (numbers, booleans,
                                      # strings); any key: a campaign axis sweeps planner.python.params.NAME
  plugin:                             # planner.type plugin (docs/extending.md): a planner from a shared library
    library: ""                       # its path (relative: to the working directory), built against this conisim
    name: ""                          # which of the library's planners
    sha256: ""                        # the library's SHA-256: empty = filled in from the loaded file (recorded);
                                      # set (a replay) = the library must have exactly this content
    params:                           # the planner's own parameters (its visit()); unset keys keep its defaults
