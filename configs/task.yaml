# The task (TaskParams): what the UAV is asked to do, as a goal in N (the paper's Sec. V).
task:
  type: leader_following              # leader_following | orbit
  point_N: [1.0, 0.0, 0.5]            # leader_following point (m): the paper's simulation
  centre_N: [1.0, 0.0, 0.5]           # orbit centre (m): the paper's simulation
  radius_m: 1.0                       # orbit radius (m): the paper's simulation (real flights: 1.5)
  omega_radps: 0.5                    # orbit angular velocity about z (rad/s): the paper's simulation
  phase_deg: 0.0                      # orbit goal's angle from N's x axis at t = 0 (deg)
