# Tuning, second round (docs/campaign.md, "Fair comparison"). The same maps, UGV goals and noise
# as planners.yaml (same seed, same unpaired axes and level names, so trial k draws the same
# seed). Rule: a best value at the edge of its sweep is extended once past the edge; the
# parameters chosen one at a time are then run together, and the combination is kept only if it
# is at least as good as the best single change.
campaign:
  name: tuning
  base: ../leader_following_medium.yaml
  seed: 7001
  trials: 10
  matrix:
    - axis: planner
      paired: true
      levels:
        coni_oa.w_max_3: [planner.type=coni_oa, planner.coni_oa.w_max=3.0]
        coni_oa.w_max_2: [planner.type=coni_oa, planner.coni_oa.w_max=2.0]
        coni_oa.w_max_4+k_p_5: [planner.type=coni_oa, planner.coni_oa.w_max=4.0, planner.coni_oa.k_p=5.0]
        coni_oa.w_max_3+k_p_5: [planner.type=coni_oa, planner.coni_oa.w_max=3.0, planner.coni_oa.k_p=5.0]
        coni_oa.w_max_2+k_p_5: [planner.type=coni_oa, planner.coni_oa.w_max=2.0, planner.coni_oa.k_p=5.0]
        vo.time_horizon_s_3: [planner.type=vo, planner.vo.time_horizon_s=3.0]
    - axis: task
      levels:
        leader_following: [task.type=leader_following]
        orbit: [task.type=orbit]
    - axis: speed
      levels:
        slow: [ugv.v_max_mps=0.5, ugv.omega_max_radps=0.5]
        fast: [ugv.v_max_mps=1.5, ugv.omega_max_radps=1.5]
