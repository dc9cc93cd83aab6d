# The obstacle world (WorldParams). The forest_* sets select the paper's maps; this file states
# every default. Paths are relative to the working directory.
world:
  source: none                        # none | random_forest | primitives | octomap
  random_forest:                      # the paper's comparison maps (FAST-Lab random-forest settings)
    size_xy_m: [26.0, 20.0]           # map extent (m), centred on centre_xy_m
    centre_xy_m: [0.0, 0.0]           # (m)
    height_m: 3.0                     # (m)
    pillars: 150                      # sparse / medium / dense = 100 / 150 / 200
    diameter_base_m: [0.5, 0.7]       # pillar diameter = U[base] * U[scale] (m)
    diameter_scale: [0.5, 1.5]        # (-)
    min_centre_spacing_m: 0.8         # between pillar centres (m)
    full_height: true                 # pillars from the ground to height_m
    top_range_m: [1.0, 3.0]           # pillar top when not full height (m)
    keep_out: []                      # rows [x, y, radius] (m): discs free of pillars (start poses)
    rings: 0                          # optional elliptical rings in vertical planes
    ring_centre_z_m: [1.0, 2.0]       # (m)
    ring_semi_axis_m: [0.5, 0.9]      # (m)
    ring_tube_radius_m: 0.05          # (m)
    max_attempts: 200000              # placement attempts before the map is declared infeasible
  primitives:                         # explicit obstacles, one row each
    cylinders: []                     # [x, y, z_lo, z_hi, radius] (m), vertical
    boxes: []                         # [cx, cy, cz, size_x, size_y, size_z] (m), yaw (deg)
    spheres: []                       # [x, y, z, radius] (m)
    rings: []                         # [cx, cy, cz] (m), yaw (deg), [semi-axis horizontal, vertical, tube radius] (m)
    capsules: []                      # [ax, ay, az, bx, by, bz, radius] (m)
  octomap_file: ""                    # .bt or .ot, for source: octomap
  ground_in_lidar: false              # LiDAR returns from z = 0 (off: the paper's comparison had none)
  ring_segments: 24                   # capsules per ring
  moving_cylinders: []                # obstacles moving at constant velocity in W, beside any source: rows
                                      # [x, y, z_lo, z_hi, radius, vx, vy] at t = 0 (m, m/s); the LiDAR and the
                                      # clearance see them, the UGV's driver does not
