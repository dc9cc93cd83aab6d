# Paper's slow UGV class (Table I): v_max = 0.5 m/s, omega_max = 0.5 rad/s.
include: [ugv]
ugv:
  v_max_mps: 0.5
  omega_max_radps: 0.5
