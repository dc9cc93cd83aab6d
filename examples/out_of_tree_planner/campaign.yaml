# The APF plugin beside CoNi-OA on two of Table I's cells (leader-following, 150 pillars, slow and
# fast UGV), paired: trial k of a cell has the same map, UGV goals and noise for both planners.
# The campaign seed (2025) and the names of the non-planner axes and levels are Table I's
# (scenarios/table1.yaml), so trial k here has trial k's seed there and `conisim table
# --against results/table1/campaign.h5` compares them trial by trial (docs/extending.md).
# From conisim's source tree, after building this example into examples/out_of_tree_planner/build:
#   build/conisim campaign examples/out_of_tree_planner/campaign.yaml --out apf/ -j 2
campaign:
  name: apf_vs_coni_oa
  base: ../../scenarios/leader_following_sparse.yaml
  seed: 2025
  trials: 10
  matrix:
    - axis: planner
      paired: true
      levels:
        coni_oa: [planner.type=coni_oa]
        apf: [planner.type=plugin, planner.plugin.library=examples/out_of_tree_planner/build/libconisim_apf.so,
              planner.plugin.name=apf]
    - axis: task
      levels:
        leader_following: [task.type=leader_following]
    - axis: obstacles
      key: world.random_forest.pillars
      values: [150]
    - axis: speed
      levels:
        slow: [ugv.v_max_mps=0.5, ugv.omega_max_radps=0.5]
        fast: [ugv.v_max_mps=1.5, ugv.omega_max_radps=1.5]
