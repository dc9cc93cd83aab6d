# The task (TaskParams): what the UAV is asked to do, as a goal in N (the paper's Sec. V).
task:
  type: leader_following              # leader_following | orbit | directional_landing | navigation
  point_N: [1.0, 0.0, 0.5]            # leader_following point (m): the paper's simulation
  centre_N: [1.0, 0.0, 0.5]           # orbit centre (m): the paper's simulation
  radius_m: 1.0                       # orbit radius (m): the paper's simulation (real flights: 1.5)
  omega_radps: 0.5                    # orbit angular velocity about z (rad/s): the paper's simulation
  phase_deg: 0.0                      # orbit goal's angle from N's x axis at t = 0 (deg)
  approach_azimuth_deg: 180.0         # landing: the side the approach comes from, from N's x axis (deg): behind the UGV
  approach_distance_m: 1.5            # landing: approach point's horizontal distance from the pad (m)
  approach_height_m: 1.0              # landing: approach height above the deck (m)
  approach_hold_s: 3.0                # landing: time held at the approach point (s)
  approach_speed_mps: 0.3             # landing: horizontal speed onto the pad (m/s)
  descent_speed_mps: 0.3              # landing: descent speed (m/s)
  touchdown_target_z_m: -0.1          # landing: the descent aims below the deck top so it ends in contact (m)
  pad_tolerance_m: 0.1                # landing success: within this of the pad centre (m)
  max_touchdown_speed_mps: 0.5        # landing success: relative speed at contact (m/s)
  max_touchdown_tilt_deg: 15.0        # landing success: tilt at contact (deg)
  goal_tolerance_m: 0.3               # navigation success: distance to point_N (m)
