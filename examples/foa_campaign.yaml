# The numpy FOA planner of examples/foa_numpy.py beside the built-in CoNi-OA and its own C++
# point-mass ablation (foa_pointmass), on Table I's sparse leader-following cells (slow and fast
# UGV), paired trial by trial (docs/python.md). Run from the repository's root, so that
# planner.python.path `examples` is found:
#   build/conisim campaign examples/foa_campaign.yaml --out foa -j 2 && build/conisim table foa/campaign.h5
campaign:
  name: foa_numpy
  base: ../scenarios/leader_following_sparse.yaml
  seed: 2025
  trials: 10
  matrix:
    - axis: planner
      paired: true
      levels:
        coni_oa: [planner.type=coni_oa]
        foa_pointmass: [planner.type=foa_pointmass]
        foa_numpy: [planner.type=python, planner.python.module=foa_numpy, planner.python.path=examples]
    - axis: speed
      levels:
        slow: [ugv.v_max_mps=0.5, ugv.omega_max_radps=0.5]
        fast: [ugv.v_max_mps=1.5, ugv.omega_max_radps=1.5]
