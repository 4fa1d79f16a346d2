# crazyflie: Bitcraze Crazyflie 2. 30 g on quad_x with 0.043 m arms; kf 2.3e-8, km 7.8e-11 and
# 2500 rad/s as RotorPy gives them (thrust-to-weight 1.95). Inertia as Foerster measured it
# (ETH 2015): RotorPy's 1.43e-5 / 1.43e-5 / 2.89e-5 break the triangle inequality
# (Jz > Jx + Jy: no rigid body has them). Motor lag 50 ms assumed.
vehicle:
  mass_kg: 0.03
  Jx_kgm2: 1.657e-5
  Jy_kgm2: 1.666e-5
  Jz_kgm2: 2.926e-5
  Jxz_kgm2: 0
  airframe: quad_x
  arm_length_m: 0.043
  kf_N_per_radps2: 2.3e-8
  km_Nm_per_radps2: 7.8e-11
  motor_tau_s: 0.05
  min_speed_radps: 0
  max_speed_radps: 2500
  max_tilt_deg: 35
  max_yaw_rate_radps: 3
  max_body_rate_radps: 6
  attitude:
    bandwidth_radps: 10
    yaw_rate_bandwidth_radps: 6
