# UAV-side frame assembly (PerceptionParams): raw points in S -> the point set in N the planner sees.
perception:
  voxel_size_m: 0.1                   # voxel-grid downsampling, centroid per voxel (m); 0 = off
  self_filter_radius_m: 0.15          # drop points within this distance of the UAV's origin (m); below R = 0.2 m
  filter_ugv_body: true               # drop points inside the UGV's body box: known in N, not an obstacle to plan around
  ugv_filter_margin_m: 0.05           # margin added to that box (m)
  deskew: false                       # per-point pose from the estimate history (else frame-end pose)
