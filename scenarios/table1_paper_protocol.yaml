# Table I under the protocol the paper's text best supports (issue 20; the argument for each
# choice is in docs/fidelity.md, "The paper protocol"). The matrix is Table I's (scenarios/
# table1.yaml), so trial k of a cell flies the same map, UGV start and goals, and noise as trial k
# of results/table1/: `conisim table F --against results/table1/campaign.h5` pairs the two runs.
#
# Each `set` entry is one reading of the paper, away from Table I's defaults:
#   sim.collision_reference=centre      "if the UAV came within 0.1 m of any obstacle": the UAV's
#                                       position, not its 0.2 m sphere (Sec. V-B)
#   ugv_driver.random_goal.speed_profile=curvature
#                                       the UGV "utilizes Ego-Planner and an MPC controller for
#                                       navigation" (Sec. V-A): its trajectories respect an
#                                       acceleration bound on every axis, so it slows in turns
#                                       (lateral limit = the UGV's a_max, 1 m/s^2)
#   planner.coni_oa.paper_form=true     CoNi-OA as published: Eq. 13 without task feed-forward,
#                                       the 3D field, no escape term, bound() at 1 m/s
# Kept at Table I's defaults, and why (docs/fidelity.md): the UGV's hard path clearance (0.15 m
# beyond its half diagonal; Ego-Planner's own hard inflation is 0.099 m), VO/AVO's filtered
# per-point velocity estimates ("each point was treated as a small obstacle to estimate its
# velocity and acceleration"), success by collisions only (no tracking criterion).
# The run uses the centre rule, so `--collision sphere --margin 0.1` re-scores it to Table I's.
campaign:
  name: table1_paper_protocol
  base: leader_following_sparse.yaml
  seed: 2025
  trials: 100
  set:
    - sim.collision_reference=centre
    - ugv_driver.random_goal.speed_profile=curvature
    - planner.coni_oa.paper_form=true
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
