# hexa_paper, the default vehicle: a MikroKopter-class hexacopter, the paper's vehicle class
# (the paper gives no numbers). 1.5 kg; inertia from a point-mass model (six 0.1 kg motor-prop
# sets on 0.3 m arms and a 0.9 kg centre body); 10-inch rotors giving about 7 N each at
# 900 rad/s (kf = 7 / 900^2; km / kf = 0.016 m, typical of APC-style props), thrust-to-weight
# 2.85; 30 ms motors; a 15 rad/s attitude loop at 500 Hz.
vehicle:
  mass_kg: 1.5
  Jx_kgm2: 0.030
  Jy_kgm2: 0.030
  Jz_kgm2: 0.058
  Jxz_kgm2: 0
  airframe: hexa_x
  arm_length_m: 0.3
  kf_N_per_radps2: 8.642e-6
  km_Nm_per_radps2: 1.383e-7
  motor_tau_s: 0.03
  min_speed_radps: 100
  max_speed_radps: 900
  max_tilt_deg: 35
  max_yaw_rate_radps: 3
  max_body_rate_radps: 6
  attitude:
    bandwidth_radps: 15
    yaw_rate_bandwidth_radps: 6
