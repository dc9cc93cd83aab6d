# Local planners (PlannerConfig). coni_oa: the paper's planner; foa_pointmass: the same field with
# a level attitude (ablation of Eq. 15); none: the goal itself, no avoidance.
# Where the paper is silent (docs/coni_oa.md): points inside the robot sphere (D_o <= 0) are
# handled by FOA's floor below; an empty cloud, or r = 0, gives no modulation (M = I, status
# `unmodulated`); every point of the frame enters the sum (no far-point cutoff); the hover input
# uses sim.gravity_mps2; a thrust axis below theta_low is lifted to it, keeping its azimuth.
planner:
  type: coni_oa                       # coni_oa | foa_pointmass | none
  coni_oa:
    d_scal_m: 0.1122                  # D_scal of Eq. 7 (m): raw weight sum 1 at 1.5 m from a pillar (conisim calibrate)
    power_s: 2.0                      # s of Eq. 7
    robot_radius_m: 0.2               # R of Eq. 7: the UAV's collision sphere (m)
    w_max: 6.39                       # w_max of Eq. 6: |r| passes 1 (normal velocity reverses) at 0.5 m
    min_distance_m: 0.001             # D_o floor (FOA: distances shifted so the least is 1e-3 m)
    k_p: 3.0                          # gain of Eq. 13 (1/s); the paper gives none: 3 halves 1's lag (docs/coni_oa.md)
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
