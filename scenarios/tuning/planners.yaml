# Tuning the planners before Table I (docs/campaign.md, "Fair comparison"): every planner gets the
# same care, two parameters each, one at a time at three values (the default and two others), the
# other parameters at their defaults. The maps are not Table I's: this campaign's seed (7001) is
# not table1.yaml's (2025), so every trial draws its own forest, UGV goals and noise (the seed of
# trial k is derived from the campaign seed). 150 pillars, both tasks, both UGV speed classes,
# 10 paired trials per cell: 20 variants x 2 x 2 x 10 = 800 trials.
# Rule: per parameter, the value with the most successes over its 40 trials; a tie keeps the
# default. The values chosen, and the counts, are in results/tuning/.
campaign:
  name: tuning
  base: ../leader_following_medium.yaml
  seed: 7001
  trials: 10
  matrix:
    - axis: planner
      paired: true
      levels:
        coni_oa: [planner.type=coni_oa]
        coni_oa.k_p_1.5: [planner.type=coni_oa, planner.coni_oa.k_p=1.5]
        coni_oa.k_p_5: [planner.type=coni_oa, planner.coni_oa.k_p=5.0]
        coni_oa.w_max_4: [planner.type=coni_oa, planner.coni_oa.w_max=4.0]
        coni_oa.w_max_9: [planner.type=coni_oa, planner.coni_oa.w_max=9.0]
        ego_planner: [planner.type=ego_planner]
        ego_planner.clearance_m_0.2: [planner.type=ego_planner, planner.ego_planner.clearance_m=0.2]
        ego_planner.clearance_m_0.35: [planner.type=ego_planner, planner.ego_planner.clearance_m=0.35]
        ego_planner.max_vel_mps_1.5: [planner.type=ego_planner, planner.ego_planner.max_vel_mps=1.5]
        ego_planner.max_vel_mps_3: [planner.type=ego_planner, planner.ego_planner.max_vel_mps=3.0]
        vo: [planner.type=vo]
        vo.time_horizon_s_0.5: [planner.type=vo, planner.vo.time_horizon_s=0.5]
        vo.time_horizon_s_2: [planner.type=vo, planner.vo.time_horizon_s=2.0]
        vo.safety_factor_0.5: [planner.type=vo, planner.vo.safety_factor=0.5]
        vo.safety_factor_2: [planner.type=vo, planner.vo.safety_factor=2.0]
        avo: [planner.type=avo]
        avo.time_horizon_s_0.5: [planner.type=avo, planner.avo.time_horizon_s=0.5]
        avo.time_horizon_s_2: [planner.type=avo, planner.avo.time_horizon_s=2.0]
        avo.delta_s_0.1: [planner.type=avo, planner.avo.delta_s=0.1]
        avo.delta_s_0.4: [planner.type=avo, planner.avo.delta_s=0.4]
    - axis: task
      levels:
        leader_following: [task.type=leader_following]
        orbit: [task.type=orbit]
    - axis: speed
      levels:
        slow: [ugv.v_max_mps=0.5, ugv.omega_max_radps=0.5]
        fast: [ugv.v_max_mps=1.5, ugv.omega_max_radps=1.5]
