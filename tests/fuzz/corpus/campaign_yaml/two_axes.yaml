campaign:
  name: seed
  base: base.yaml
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
        slow: [ugv.v_max_mps=0.5, ugv.omega_max_radps=0.5]
        fast: [ugv.v_max_mps=1.5]
