# Issue 21 (the default part since this run): scenarios/table1_paper_protocol_coni_oa_dynamic.yaml
# with coni_oa_dynamic's `velocity_part: approach` (the obstacles' velocity towards the UAV along r
# only; docs/coni_oa_dynamic.md, "Which velocity"). Everything else, seeds included, is that file's,
# so `conisim table THIS.h5 --against THAT.h5` measures the option trial by trial.
campaign:
  name: table1_paper_protocol_coni_oa_dynamic_approach
  base: leader_following_sparse.yaml
  seed: 2025
  trials: 100
  set:
    - planner.coni_oa_dynamic.velocity_part=approach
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
