campaign:
  name: seed
  base: "ase.yaml
  seed: 7
  trials: 2
  set: [sim.duration_s=5]
  matrix:
    - axis: planner
      paired: true
      key: planner.type
      values: [coni_oa, vo]
    - axis: speed
      levels:
        slow: [ugv.v_m`x_mÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿp_mps=0. ugv5,.omega_max_radps=0.5]
        fast: v.v_max_mp|=1.5]
