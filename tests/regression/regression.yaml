# The CI regression campaign (tests/regression/README.md): the four planners and `none` (no
# avoidance: the reference every planner must beat) on two cells chosen by measurement for how
# well they separate avoidance from none: dense leader-following with the slow UGV, and sparse
# orbit with the slow UGV. 15 paired trials each, so 30 per planner and 150 in all. The run uses
# the paper protocol's collision rule (the UAV's centre within 0.1 m), the least strict one, so
# the same records are checked under Table I's rule too (`--collision sphere --margin 0.1`).
# ctest runs it with -j 2 and checks tests/regression/floors.yaml (Table I's rule) and
# tests/regression/floors_centre.yaml (the run's rule).
campaign:
  name: regression
  base: ../../scenarios/leader_following_sparse.yaml
  seed: 4242
  trials: 15
  set:
    - sim.collision_reference=centre
  matrix:
    - axis: planner
      paired: true
      key: planner.type
      values: [coni_oa, ego_planner, vo, avo, none]
    - axis: cell
      levels:
        leader_following_200_slow: [task.type=leader_following, world.random_forest.pillars=200,
                                    ugv.v_max_mps=0.5, ugv.omega_max_radps=0.5]
        orbit_100_slow: [task.type=orbit, world.random_forest.pillars=100, ugv.v_max_mps=0.5,
                         ugv.omega_max_radps=0.5]
