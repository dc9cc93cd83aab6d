# Issue 21: coni_oa_dynamic (`velocity_part: full`, the moving-obstacle form as written) flown on
# the paper protocol's matrix, settings and seeds (scenarios/table1_paper_protocol.yaml, whose
# header argues each setting). coni_oa_dynamic shares planner.coni_oa, so `paper_form=true` makes it
# the published CoNi-OA (Eq. 13 without feed-forward, the 3D field, no escape term, bound() at 1
# m/s) with the obstacle-velocity extension on top. Join: `conisim merge
# results/table1_paper_protocol/campaign.h5 THIS.h5 --join planner`.
campaign:
  name: table1_paper_protocol_coni_oa_dynamic
  base: leader_following_sparse.yaml
  seed: 2025
  trials: 100
  set:
    - planner.coni_oa_dynamic.velocity_part=full   # the form as written (the default was full when this ran)
    - sim.collision_reference=centre
    - ugv_driver.random_goal.speed_profile=curvature
    - planner.coni_oa.paper_form=true
  matrix:
    - axis: planner
      paired: true
      key: planner.type
      values: [coni_oa_dynamic]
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
