# The UGV's driver (UgvDriverConfig). random_goal: the paper's randomly driven UGV (Sec. V): a
# uniformly drawn goal, free and reachable, at least min_goal_distance_m from the start; an A* path
# on the occupancy grid inflated by the UGV's half diagonal plus a margin; pure-pursuit tracking
# within v_max and omega_max (the drive model adds the acceleration limits). The UAV stack never
# sees the goal or the path. open_loop replays a command table (docs/configuration.md).
ugv_driver:
  type: open_loop                     # open_loop | random_goal
  open_loop:
    interpolation: hold
    commands: [[0.0, 0.0, 0.0]]       # rows [t (s), v (m/s), omega (rad/s)]; at rest
  random_goal:
    area_xy_m: [-12.0, 12.0, -9.0, 9.0]  # goals in [x_min, x_max] x [y_min, y_max] (m): the 26 x 20 m map less 1 m
    min_goal_distance_m: 8.0          # (m)
    grid_resolution_m: 0.1            # occupancy grid cell (m)
    inflation_margin_m: 0.15          # added to the UGV's half diagonal (0.375 m) (m)
    grid_margin_m: 2.0                # grid beyond the area and the start (m)
    lookahead_m: 0.8                  # pure-pursuit lookahead (m)
    goal_tolerance_m: 0.3             # goal reached within (m)
    turn_in_place_deg: 60.0           # heading error above which the UGV turns on the spot (deg)
    max_goal_draws: 1000              # draws before the outcome is no_ugv_goal
