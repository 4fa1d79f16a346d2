scenario: paper
vehicle:
  preset: hexa_paper  # derived: thrust-to-weight 2.86, hover rotor speed 532.6 rad/s, hover throttle 0.35 of max thrust (0.592 of max speed)
  mass_kg: 1.5
  gravity_mps2: 9.8066499999999994
  Jx_kgm2: 0.029999999999999999
  Jy_kgm2: 0.029999999999999999
  Jz_kgm2: 0.058000000000000003
  Jxz_kgm2: 0
  rotors:
    - {position_b_m: [0.25980762113533162, 0.14999999999999997, 0], spin: 1}
    - {position_b_m: [1.8369701987210297e-17, 0.29999999999999999, 0], spin: -1}
    - {position_b_m: [-0.25980762113533151, 0.15000000000000011, 0], spin: 1}
    - {position_b_m: [-0.25980762113533162, -0.14999999999999991, 0], spin: -1}
    - {position_b_m: [-5.5109105961630889e-17, -0.29999999999999999, 0], spin: 1}
    - {position_b_m: [0.25980762113533162, -0.14999999999999988, 0], spin: -1}
  kf_N_per_radps2: 8.6419999999999996e-06
  km_Nm_per_radps2: 1.3829999999999999e-07
  motor_tau_s: 0.029999999999999999
  min_speed_radps: 100
  max_speed_radps: 900
  mixer: thrust_first
  max_tilt_deg: 35
  max_yaw_rate_radps: 3
  max_body_rate_radps: 6
  attitude:
    type: euler_cascade
    rate_hz: 500
    bandwidth_radps: 15
    damping: 0.70710678118654757
    yaw_rate_bandwidth_radps: 6
trajectory:
  type: figure_eight
  heading: rotating
  psi0_rad: 0
  rotor_margin: 0.10000000000000001
  alpha_m: 1
  beta_m: 0.75
  gamma_m: 0.5
  eta_m: 1
  lap_s: 15
controller:
  type: flatness
  output: attitude_yaw_rate
  rates_tilt_gain_per_s: 8
  rates_yaw_gain_per_s: 3
  rates_lead_s: 0
  weights_bandwidth_radps: 0
  q_position: [16, 16, 25]
  q_velocity: [2, 2, 2]
  q_heading: 9
  q_position_integral: [9, 9, 36]
  q_heading_integral: 1
  r_acceleration: [1, 1, 1]
  r_yaw_rate: 1
  integrator_limit_position: [0.5, 0.5, 0.5]
  integrator_limit_heading: 0.5
  drag_compensation_b_per_s: [0, 0, 0]
  drag_compensation_quadratic_per_m: 0
  thrust_adaptation_gain: 0
  latency_compensation_s: 0.02
  tilt_lead_s: 0
  thrust_lead_s: 0
  pid:
    kp: [18.75, 18.75, 18.75]
    ki: [15.625, 15.625, 15.625]
    kd: [7.5, 7.5, 7.5]
    k_heading: 3
    integrator_limit: [0.192, 0.192, 0.192]
  disturbance:
    enabled: false
    bandwidth_radps: 10
    max_accel_mps2: 15
    thrust_lag_s: 0.029999999999999999
    lead_s: 0
environment:
  aero: linear
  drag:
    enabled: true
    rotor_drag_b_Nspm: [0.29999999999999999, 0.29999999999999999, 0.10000000000000001]
    body_cda_m2: 0.050000000000000003
    air_density_kgpm3: 1.2250000000000001
  rotor_aero:
    rotor_drag_inplane: 3.0000000000000001e-05
    rotor_drag_axial: 4.0000000000000003e-05
    translational_lift_Ns2pm2: 0.002
    parasitic_b_Ns2pm2: [0.0060000000000000001, 0.0060000000000000001, 0.012]
  wind:
    enabled: true
    mean_ned_mps: [0.10000000000000001, 0, 0]
    gust_sigma_mps: 0.14999999999999999
    gust_tau_s: 2
  motion_capture:
    enabled: true
    position_sigma_m: 0.00050000000000000001
    velocity_sigma_mps: 0.01
    attitude_sigma_rad: 0.0050000000000000001
    latency_s: 0.02
  mismatch:
    mass_fraction: -0.047619047619047616
    kf_fraction: 0.052631578947368425
simulation:
  physics_rate_hz: 1000
  control_rate_hz: 100
  duration_s: 30
  metrics_start_s: 5
  seed: 1
  divergence_limit_m: 5
  force: false
link:
  autopilot: ardupilot
  telemetry_rate_hz: 100
  telemetry_timeout_s: 0.5
  connect_timeout_s: 10
  stream_before_mode_s: 1
  command_timeout_s: 5
  arm_wait_s: 60
  max_start_distance_m: 3
  ramp_speed_mps: 0.5
  ramp_accel_mps2: 1
  ramp_yaw_rate_radps: 1
  hold_s: 2
  max_position_error_m: 1
  end: land
  failsafe: land
  hover_estimator: false
  velocity_from_position: false
  state_delay_s: auto
  thrust:
    hover_throttle: 0.45000000000000001
    curve_factor: 0
    lag_s: auto
  mocap:
    source: none
    sensor: 0
    frame: z_up
    latency_s: 0
    forward: true
    forward_rate_hz: 50
    noise_m: 0.00050000000000000001
    jerk_noise: 4
reference:
  rate_hz: 100
  duration_s: 0
