# hummingbird: the AscTec Hummingbird with RotorPy's parameters. 0.5 kg, inertia 3.65e-3 /
# 3.68e-3 / 7.03e-3 kg m^2, kf 5.57e-6, km 1.36e-7, quad_x with 0.17 m arms, 5 ms motors,
# 0-1500 rad/s.
vehicle:
  mass_kg: 0.5
  Jx_kgm2: 3.65e-3
  Jy_kgm2: 3.68e-3
  Jz_kgm2: 7.03e-3
  Jxz_kgm2: 0
  airframe: quad_x
  arm_length_m: 0.17
  kf_N_per_radps2: 5.57e-6
  km_Nm_per_radps2: 1.36e-7
  motor_tau_s: 0.005
  min_speed_radps: 0
  max_speed_radps: 1500
  max_tilt_deg: 35
  max_yaw_rate_radps: 3
  max_body_rate_radps: 6
  attitude:
    bandwidth_radps: 20
    yaw_rate_bandwidth_radps: 6
