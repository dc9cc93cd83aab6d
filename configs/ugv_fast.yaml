# Paper's fast UGV class (Table I): v_max = 1.5 m/s, omega_max = 1.5 rad/s.
include: [ugv]
ugv:
  v_max_mps: 1.5
  omega_max_radps: 1.5
