# Issue 19: Table I's 12 CoNi-OA cells alone (scenarios/table1.yaml's matrix and seeds, default
# protocol), to measure what a change to CoNi-OA's arithmetic does to its success rates. The seeds
# depend on the campaign seed, the unpaired levels and the trial only (not on the name), so trial k
# of a cell flies the same map, UGV start and goals, and noise as trial k of results/table1/, and
# `conisim table THIS.h5 --against results/table1/campaign.h5` pairs them
# (results/table1_coni_oa_kernel/README.md).
campaign:
  name: table1_coni_oa
  base: leader_following_sparse.yaml   # the paper's map, UGV driver, trial end rules, LF point (1, 0, 0.5)
  seed: 2025
  trials: 100
  matrix:
    - axis: planner
      paired: true
      key: planner.type
      values: [coni_oa]
    - axis: task
      levels:
        leader_following: [task.type=leader_following]
        orbit: [task.type=orbit]       # radius 1.0 m at 0.5 rad/s about (1, 0, 0.5) (configs/task.yaml)
    - axis: obstacles
      key: world.random_forest.pillars
      values: [100, 150, 200]
    - axis: speed
      levels:
        slow: [ugv.v_max_mps=0.5, ugv.omega_max_radps=0.5]
        fast: [ugv.v_max_mps=1.5, ugv.omega_max_radps=1.5]
