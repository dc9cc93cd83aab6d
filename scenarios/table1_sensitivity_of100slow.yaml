# Table I's sensitivity study (issue 20; results/table1_sensitivity/README.md, docs/fidelity.md):
# each protocol choice the paper leaves open, varied one at a time on one of Table I's cells where
# it matters (the twin file holds the other), with 50 paired trials per variant (the `variant`
# axis is paired: trial k of every variant flies the same map, UGV goal and noise).
#
# The whole campaign runs with the looser collision reading (the UAV's centre within 0.1 m), so
# `conisim table --collision sphere --margin 0.1` re-scores it exactly to Table I's rule (the
# sphere within 0.1 m); both readings of the paper's sentence come from one run.
#
# Variants (each one key away from Table I's defaults):
#   table1          Table I's configuration
#   inflation_0_4   the UGV's A* inflation margin 0.4 m instead of 0.15 m
#   curvature       the UGV slows for the path's curvature (1 m/s^2 lateral)
#   velocity_raw    VO/AVO: unfiltered, unclamped obstacle velocities
#   velocity_none   VO/AVO: every point at rest in N
#   paper_form      CoNi-OA as published (no feed-forward, 3D field, no escape, 1 m/s cap)
#   speed_cap_2     CoNi-OA's bound() at 2 m/s instead of 1 m/s
# A variant that touches one planner's keys leaves the other planners' trials bit-identical to
# table1's: those pairs have no discordance by construction, a check of determinism.
campaign:
  name: table1_sensitivity_of100slow
  base: leader_following_sparse.yaml
  seed: 2025
  trials: 50
  set: [sim.collision_reference=centre]
  # Table I's axes with one level each: trial k has Table I's seed for trial k of this cell, so
  # the table1 variant re-scored to the sphere rule is Table I's own trial (results/table1).
  matrix:
    - axis: planner
      paired: true
      key: planner.type
      values: [coni_oa, ego_planner, vo, avo]
    - axis: task
      levels:
        orbit: [task.type=orbit]
    - axis: obstacles
      key: world.random_forest.pillars
      values: [100]
    - axis: speed
      levels:
        slow: [ugv.v_max_mps=0.5, ugv.omega_max_radps=0.5]
    - axis: variant
      paired: true
      levels:
        table1: []
        inflation_0_4: [ugv_driver.random_goal.inflation_margin_m=0.4]
        curvature: [ugv_driver.random_goal.speed_profile=curvature]
        velocity_raw: [planner.vo.obstacle_velocity=raw, planner.avo.obstacle_velocity=raw]
        velocity_none: [planner.vo.obstacle_velocity=none, planner.avo.obstacle_velocity=none]
        paper_form: [planner.coni_oa.paper_form=true]
        speed_cap_2: [planner.coni_oa.speed_cap_mps=2.0]
