# Dynamics validation: an aggressive open-loop command sequence for the UAV over a UGV on a
# curved, accelerating path (the Eq. (1) check in tests/dynamics uses the same kind of motion).
name: open_loop_aggressive
include: [sim, uav, ugv_fast, estimate]
sim:
  duration_s: 6.0
  end_on_contact: false             # flown open loop past the UGV: a dynamics check, not a trial
  record_rate_hz: 1000.0
initial:
  uav_p_NB_N: [0.0, 0.0, 2.0]
ugv_driver:
  type: open_loop
  open_loop:
    interpolation: linear
    commands:                       # [t (s), v (m/s), omega (rad/s)]
      - [0.0, 0.2, 0.3]
      - [2.0, 1.5, 1.2]
      - [4.0, 0.8, -1.5]
      - [6.0, 1.2, 0.4]
uav_controller:
  type: open_loop
  open_loop:
    interpolation: hold
    commands:                       # [t (s), T (m/s^2), Omega_B x, y, z (rad/s)]
      - [0.0, 9.81, 0.0, 0.0, 0.0]
      - [0.5, 14.0, 2.0, 0.0, 1.0]
      - [0.8, 12.0, -2.0, 1.5, 0.0]
      - [1.4, 9.0, 0.5, -2.5, -1.0]
      - [2.0, 16.0, 0.0, 0.5, 2.0]
      - [2.6, 6.0, -1.0, 1.0, 0.0]
      - [3.2, 11.0, 1.5, -1.0, -2.0]
      - [4.0, 9.81, 0.0, 0.0, 0.0]
