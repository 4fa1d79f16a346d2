# racer_5in: a 5-inch racing quad. 0.8 kg on quad_x with 0.11 m arms; 9.8 N per rotor at its
# 3000 rad/s top speed (kf = 9.8 / 3000^2, thrust-to-weight 5; km / kf = 0.012 m); 20 ms
# motors; 70 deg of tilt, 10 rad/s of yaw rate, 20 rad/s body-rate commands, a 25 rad/s
# attitude loop and a 15 rad/s yaw-rate loop. No measured inertia: the point-mass model
# (the mass and the rotors given without it).
vehicle:
  mass_kg: 0.8
  airframe: quad_x
  arm_length_m: 0.11
  kf_N_per_radps2: 1.0888888888888889e-06
  km_Nm_per_radps2: 1.3066666666666666e-08
  motor_tau_s: 0.02
  min_speed_radps: 300
  max_speed_radps: 3000
  max_tilt_deg: 70
  max_yaw_rate_radps: 10
  max_body_rate_radps: 20
  attitude:
    bandwidth_radps: 25
    yaw_rate_bandwidth_radps: 15
