# A small campaign for a first look (scripts/demo.sh runs it): one cell of each task (sparse
# forest, slow UGV), all four planners, 3 paired trials each; 24 trials, about a minute on
# 2 cores with -j 2. The full comparison is scenarios/table1.yaml.
campaign:
  name: quick
  base: leader_following_sparse.yaml
  seed: 11
  trials: 3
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
      values: [100]
    - axis: speed
      levels:
        slow: [ugv.v_max_mps=0.5, ugv.omega_max_radps=0.5]
