# The local Slurm cluster's campaign (scripts/slurm/test_local_cluster.sh): scenarios/quick.yaml's
# cells with the fast UGV and one trial each, 8 short trials, so the CI stage takes a few minutes.
campaign:
  name: cluster_test
  base: ../../scenarios/leader_following_sparse.yaml
  seed: 11
  trials: 1
  matrix:
    - axis: planner
      paired: true
      key: planner.type
      values: [coni_oa, ego_planner, vo, avo]
    - axis: task
      levels:
        leader_following: [task.type=leader_following]
        orbit: [task.type=orbit]
    - axis: speed
      levels:
        fast: [ugv.v_max_mps=1.5, ugv.omega_max_radps=1.5]
