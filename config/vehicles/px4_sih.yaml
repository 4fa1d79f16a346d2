# px4_sih: PX4's SIH quadrotor (airframe 10040 sihsim_quadx) with PX4's default parameters,
# read in PX4's simulator_sih/sih_params.c and mc_att_control_params.c: 1 kg (SIH_MASS),
# inertia 0.025 / 0.025 / 0.030 kg m^2 (SIH_IXX, SIH_IYY, SIH_IZZ), quad_x with 0.2 m arms
# (SIH_L_ROLL), 5 N per rotor (SIH_T_MAX: kf = 5 / 1000^2 at an assumed 1000 rad/s) and
# 0.1 N m of yaw per rotor (SIH_Q_MAX: km / kf = 0.02 m), 0.05 s motors (SIH_T_TAU). PX4's
# attitude loop: MC_ROLL_P = MC_PITCH_P = 4 1/s behind its rate loop, as a natural frequency
# of 8 rad/s at damping 1 (an angle gain w / (2 zeta) = 4 1/s, a rate gain 2 zeta w = 16 1/s;
# a PX4 SIH flight's roll response fitted 6.5-9 rad/s at 1.0-1.1). SIH's own drag (SIH_KDV,
# 1 N/(m/s) in every direction) is the world's, not the vehicle's: config/px4_sih.yaml.
vehicle:
  mass_kg: 1.0
  Jx_kgm2: 0.025
  Jy_kgm2: 0.025
  Jz_kgm2: 0.030
  Jxz_kgm2: 0
  airframe: quad_x
  arm_length_m: 0.2
  kf_N_per_radps2: 5.0e-6
  km_Nm_per_radps2: 1.0e-7
  motor_tau_s: 0.05
  min_speed_radps: 100
  max_speed_radps: 1000
  max_tilt_deg: 35
  max_yaw_rate_radps: 3.49  # MC_YAWRATE_MAX 200 deg/s
  max_body_rate_radps: 3.84  # MC_ROLLRATE_MAX 220 deg/s
  attitude:
    bandwidth_radps: 8
    damping: 1.0
