# Table I with the NMPC's linear solver set to MUMPS: the twin of scenarios/table1.yaml (the dense
# solver, the default since issue 19), the same seed and axes, so each of its trials pairs with
# the trial of the same key there and `conisim table --against` tests every cell's change
# (results/table1/README.md).
campaign:
  name: table1
  base: leader_following_sparse.yaml
  seed: 2025
  trials: 100
  set: [uav_controller.mpc.linear_solver=mumps]
  matrix:
    - axis: planner
      paired: true
      key: planner.type
      values: [coni_oa, ego_planner, vo, avo]
    - axis: task
      levels:
        leader_following: [task.type=leader_following]
        orbit: [task.type=orbit]
    - axis: obstacles
      key: world.random_forest.pillars
      values: [100, 150, 200]
    - axis: speed
      levels:
        slow: [ugv.v_max_mps=0.5, ugv.omega_max_radps=0.5]
        fast: [ugv.v_max_mps=1.5, ugv.omega_max_radps=1.5]
