# The CI regression campaign (tests/regression/README.md): all four planners on two cells, the
# sparse forest with the slow UGV in leader-following and with the fast UGV on the orbit, 10
# paired trials each, so 20 trials per planner and 80 in all. ctest runs it with -j 2 and checks
# every planner's successes against tests/regression/floors.yaml.
campaign:
  name: regression
  base: ../../scenarios/leader_following_sparse.yaml
  seed: 4242
  trials: 10
  matrix:
    - axis: planner
      paired: true
      key: planner.type
      values: [coni_oa, ego_planner, vo, avo]
    - axis: cell
      levels:
        leader_following_100_slow: [task.type=leader_following, world.random_forest.pillars=100,
                                    ugv.v_max_mps=0.5, ugv.omega_max_radps=0.5]
        orbit_100_fast: [task.type=orbit, world.random_forest.pillars=100, ugv.v_max_mps=1.5, ugv.omega_max_radps=1.5]
