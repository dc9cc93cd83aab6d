# CoNi-MPC (NmpcParams): the NMPC that tracks every planner's reference (paper Sec. IV-C, Eq. 16),
# on the non-inertial model f_N of Eq. (1) with N held over the horizon and beta = 0 (paper).
# Weights, bounds, horizon and step: the public CoNi-MPC configuration (ACADO RTI there; Ipopt on
# the condensed problem here, docs/mpc.md). Ipopt options by Ipopt's own names, measured for this
# problem on this machine (docs/mpc.md, "What was tried").
uav_controller:
  budget_s: 0.0                       # wall-time budget per control tick (s); 0 = none (results never depend on the machine)
  mpc:
    horizon: 20                       # H shooting intervals (CoNi-MPC: 20)
    dt_s: 0.1                         # interval (s) (CoNi-MPC: 0.1)
    Q_p: [500.0, 500.0, 500.0]        # position weight (1/m^2) (CoNi-MPC)
    Q_v: [10.0, 10.0, 10.0]           # velocity weight (s^2/m^2) (CoNi-MPC)
    Q_q: [50.0, 50.0, 50.0, 50.0]     # quaternion weight, components w, x, y, z (CoNi-MPC)
    R: [1.0, 10.0, 10.0, 10.0]        # input weight, [T, Omega_x, Omega_y, Omega_z] (CoNi-MPC)
    Q_final_p: [500.0, 500.0, 500.0]  # terminal weights: the state block of Q (CoNi-MPC)
    Q_final_v: [10.0, 10.0, 10.0]
    Q_final_q: [50.0, 50.0, 50.0, 50.0]
    thrust_min_mps2: 2.0              # collective thrust / mass bounds (m/s^2) (CoNi-MPC)
    thrust_max_mps2: 20.0
    rate_rp_max_radps: 3.14           # |Omega_x|, |Omega_y| (rad/s) (CoNi-MPC)
    rate_yaw_max_radps: 3.14          # |Omega_z| (rad/s) (CoNi-MPC)
    vz_max_mps: 1.0                   # |v_z| <= this on the predicted states (m/s) (CoNi-MPC); 0 = no bound
    vz_bound: soft                    # soft | hard: hard constraints need ~10 warm iterations from far starts (docs/mpc.md)
    vz_soft_weight: 100000.0          # w_vz of the soft bound's penalty w_vz max(0, |v_z| - vz_max)^2 (s^2/m^2)
    use_beta: false                   # keep the angular acceleration in the model (the paper: beta = 0)
    hessian: gauss_newton             # gauss_newton | exact (docs/mpc.md: exact is ~3x slower per iteration)
    shift_warm_start: false           # shift the previous solution by the elapsed time (measured: more iterations)
    fast_ipopt_clock: true            # Ipopt's CPU clock without a system call, process-wide (docs/mpc.md)
    keep_freed_memory: true           # malloc keeps MUMPS' freed work arrays, process-wide (docs/mpc.md)
    inject_failure_every: 0           # fault injection: every k-th solve fails (0: never)
    linear_solver: dense              # dense (Bunch-Kaufman behind MA27's interface, thread-safe) | mumps (docs/mpc.md)
    ipopt:
      tol: 0.0001
      acceptable_tol: 0.001
      acceptable_iter: 1
      max_iter: 3                     # warm-started solves: the real-time cap (docs/mpc.md)
      cold_max_iter: 100              # the first solve (and after a reset): converge
      mu_strategy: monotone           # monotone | adaptive
      mu_init: 1.0e-06                # for warm starts (cold starts use 0.1)
      warm_start_init_point: true
      warm_start_push: 1.0e-09        # every warm_start_*_push and _frac
      mumps_scaling: 0                # (linear_solver: mumps) MUMPS' default scaling (77) costs ~30 % here
      mumps_permuting_scaling: 0
      mumps_pivtol: 0.0
      min_refinement_steps: 0
      mumps_mem_percent: 1000         # MUMPS workspace headroom (%), Ipopt's default
      print_level: 0                  # 0 silent .. 12
  plugin:                             # uav_controller.type plugin (docs/extending.md): a controller from a shared library
    library: ""                       # as planner.plugin: path, name, recorded SHA-256, its own params
    name: ""
    sha256: ""
    params:
