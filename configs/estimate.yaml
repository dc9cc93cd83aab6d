# The relative-state estimate the UAV stack receives (EstimateNoiseParams): white Gaussian noise
# like a motion-capture system's (the paper's flights used NOKOV mocap).
estimate:
  position_sigma_m: 0.001     # (m)
  velocity_sigma_mps: 0.01    # (m/s)
  attitude_sigma_deg: 0.1     # per axis (deg)
