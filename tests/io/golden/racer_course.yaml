scenario: fast
vehicle:
  preset: racer_5in  # derived: thrust-to-weight 5, hover rotor speed 1342 rad/s, hover throttle 0.2 of max thrust (0.447 of max speed)
  mass_kg: 0.80000000000000004
  gravity_mps2: 9.8066499999999994
  Jx_kgm2: 0.0025168000000000005
  Jy_kgm2: 0.0025168000000000005
  Jz_kgm2: 0.0044528000000000007
  Jxz_kgm2: 0
  rotors:
    - {position_b_m: [0.07778174593052023, 0.077781745930520216, 0], spin: 1}
    - {position_b_m: [-0.077781745930520216, 0.07778174593052023, 0], spin: -1}
    - {position_b_m: [-0.077781745930520244, -0.077781745930520216, 0], spin: 1}
    - {position_b_m: [0.077781745930520216, -0.077781745930520244, 0], spin: -1}
  kf_N_per_radps2: 1.0888888888888889e-06
  km_Nm_per_radps2: 1.3066666666666666e-08
  motor_tau_s: 0.02
  min_speed_radps: 300
  max_speed_radps: 3000
  mixer: thrust_first
  max_tilt_deg: 70
  max_yaw_rate_radps: 10
  max_body_rate_radps: 20
  attitude:
    type: quaternion
    rate_hz: 500
    bandwidth_radps: 25
    damping: 0.70710678118654757
    yaw_rate_bandwidth_radps: 15
trajectory:
  type: waypoints
  heading: along_path
  psi0_rad: 0
  heading_min_speed_mps: 0.10000000000000001
  max_speed_mps: 12
  max_accel_mps2: 15
  rotor_margin: 0.10000000000000001
  waypoints_ned_m:
    - [0, 0, -2]
    - [12, 0, -2]
    - [18, 6, -3]
    - [12, 12, -2]
    - [0, 12, -2]
    - [-6, 6, -3]
    - [0, 0, -2]
  segment_s: [2.5839049569196786, 1.1491876623454627, 1.0490697508846243, 1.0506834094868573, 1.1653499418983211, 2.6029461850130029]
  speed_mps: 0.5
  planned: segment_s chosen by time_allocation=fastest
controller:
  type: flatness
  output: rates
  rates_tilt_gain_per_s: 15
  rates_yaw_gain_per_s: 3
  rates_lead_s: 0.059999999999999998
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
  thrust_lead_s: 0.025000000000000001
  pid:
    kp: [18.75, 18.75, 18.75]
    ki: [15.625, 15.625, 15.625]
    kd: [7.5, 7.5, 7.5]
    k_heading: 3
    integrator_limit: [0.192, 0.192, 0.192]
  disturbance:
    enabled: true
    bandwidth_radps: 12.5
    max_accel_mps2: 15
    thrust_lag_s: 0.02
    lead_s: 0
environment:
  aero: linear
  drag:
    enabled: true
    rotor_drag_b_Nspm: [0.14999999999999999, 0.14999999999999999, 0.050000000000000003]
    body_cda_m2: 0.01
    air_density_kgpm3: 1.2250000000000001
  rotor_aero:
    rotor_drag_inplane: 3.0000000000000001e-05
    rotor_drag_axial: 4.0000000000000003e-05
    translational_lift_Ns2pm2: 0.002
    parasitic_b_Ns2pm2: [0.0060000000000000001, 0.0060000000000000001, 0.012]
  wind:
    enabled: true
    mean_ned_mps: [1, 0, 0]
    gust_sigma_mps: 0.29999999999999999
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
  duration_s: 14.601141906547946
  metrics_start_s: 0
  metrics_end_s: 9.6011419065479462
  seed: 1
  divergence_limit_m: 5
  force: false
link:
  autopilot: px4
  telemetry_rate_hz: 100
  telemetry_timeout_s: 0.5
  connect_timeout_s: 10
  stream_before_mode_s: 1
  command_timeout_s: 5
  arm_wait_s: 60
  max_start_distance_m: 3
  ramp_speed_mps: 1
  ramp_accel_mps2: 1
  ramp_yaw_rate_radps: 1
  hold_s: 2
  max_position_error_m: 1
  end: hold
  failsafe: hold
  hover_estimator: true
  velocity_from_position: false
  state_delay_s: auto
  thrust:
    hover_throttle: auto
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
