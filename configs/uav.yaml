# The quadrotor (QuadrotorParams). Mass and thrust-to-weight are the paper's platform
# (974.4 g, 2.78 on a 6S battery, Sec. V-A); the rest are typical of a 0.9-1 kg quadrotor of that
# class, since the paper does not publish them.
uav:
  mass_kg: 0.974
  inertia_kgm2: [0.0049, 0.0049, 0.0088]   # principal moments (kg m^2)
  arm_length_m: 0.125                       # centre to rotor axis, X layout (m)
  thrust_to_weight: 2.78                    # full thrust of all rotors / weight (-)
  rotor_thrust_coeff: 2.0e-6                # rotor thrust f = k_f w^2 (N s^2/rad^2): hover at ~1090 rad/s
  rotor_torque_ratio_m: 0.016               # rotor drag torque per unit thrust (m)
  motor_time_constant_s: 0.033              # first-order lag of rotor speed (s)
  min_rotor_thrust_N: 0.0                   # idle thrust per rotor (N)
  rotor_drag_per_mass: [0.3, 0.3, 0.0]      # linear rotor drag a = -R D R^T v (1/s), the model of
                                            # Faessler et al., RA-L 2018; not in the NMPC's model
  collision_radius_m: 0.2                   # sphere enclosing the vehicle (m); also CoNi-OA's R
  rate_loop:                                # inner body-rate PID, gains per rad/s of rate error
    rate_hz: 1000.0                         # (Hz), >= 500
    kp: [70.0, 70.0, 35.0]                  # (1/s)
    ki: [0.0, 0.0, 0.0]                     # (1/s^2); no torque bias in the model to reject
    kd: [1.6, 1.6, 0.8]                     # (-), on the measured rate
    integral_limit_rad: 0.5                 # anti-windup clamp on the integrated rate error (rad)
