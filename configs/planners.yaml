# Local planners (PlannerConfig). coni_oa: the paper's planner; foa_pointmass: the same field with
# a level attitude (ablation of Eq. 15); none: the goal itself, no avoidance.
# Where the paper is silent (docs/coni_oa.md): points inside the robot sphere (D_o <= 0) are
# handled by FOA's floor below; an empty cloud, or r = 0, gives no modulation (M = I, status
# `unmodulated`); every point of the frame enters the sum (no far-point cutoff); the hover input
# uses sim.gravity_mps2; a thrust axis below theta_low is lifted to it, keeping its azimuth.
planner:
  type: coni_oa                       # coni_oa | foa_pointmass | none
  coni_oa:
    d_scal_m: 0.13                    # D_scal of Eq. 7 (m): raw weight sum 1 at 1.5 m from a pillar (conisim calibrate)
    power_s: 2.0                      # s of Eq. 7
    robot_radius_m: 0.2               # R of Eq. 7: the UAV's collision sphere (m)
    w_max: 5.2                        # w_max of Eq. 6: |r| passes 1 (normal velocity reverses) at 0.5 m
    min_distance_m: 0.001             # D_o floor (FOA: distances shifted so the least is 1e-3 m)
    k_p: 1.0                          # gain of Eq. 13 (1/s)
    tail_power_c: 2.0                 # c of Eq. 12 (the paper: 2)
    theta_low_deg: 30.0               # lowest elevation of the thrust axis (deg)
    horizon: 20                       # h of Algorithm 2 (the NMPC horizon)
    dt_s: 0.1                         # dt of Algorithm 2 (s)
