# Issue 21: coni_oa_dynamic (`velocity_part: full`, the moving-obstacle form as written) flown on
# Table I's matrix and seeds (scenarios/table1.yaml), default protocol. The seeds depend on the
# campaign seed, the unpaired levels and the trial only (not on the name), so trial k of a cell
# flies the same map, UGV start and goals, and noise as trial k of results/table1/; `conisim merge
# results/table1/campaign.h5 THIS.h5 --join planner` makes the five-planner table
# (results/table1_coni_oa_dynamic/README.md).
campaign:
  name: table1_coni_oa_dynamic
  base: leader_following_sparse.yaml   # the paper's map, UGV driver, trial end rules, LF point (1, 0, 0.5)
  seed: 2025
  trials: 100
  set: [planner.coni_oa_dynamic.velocity_part=full]   # the form as written (the default was full when this ran)
  matrix:
    - axis: planner
      paired: true
      key: planner.type
      values: [coni_oa_dynamic]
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
