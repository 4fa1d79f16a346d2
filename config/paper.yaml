# The paper's experiment (Ferrin et al., Sec. VI) as flown by default: every value here is the
# default, written out to show the sections. `flatflight config` prints all of them.
scenario: paper            # paper | ideal
trajectory:
  type: figure_eight       # figure_eight | circle | hover | waypoints | samples
  alpha_m: 1.0             # eq. (29) amplitudes [m]
  beta_m: 0.75
  gamma_m: 0.5
  eta_m: 1.0
  lap_s: 15.0              # one lap: omega = 4 pi / lap_s
  heading: rotating        # constant | rotating (omega/2, eq. 29) | rate
vehicle:
  preset: hexa_paper       # hexa_paper | racer_5in | crazyflie | hummingbird
  airframe: hexa_x         # quad_plus | quad_x | hexa_plus | hexa_x | octo_plus | octo_x
  arm_length_m: 0.3
  mass_kg: 1.5
  Jx_kgm2: 0.030           # inertia [kg m^2]: a changed mass or airframe without it takes
  Jy_kgm2: 0.030           # the point-mass model's (README, "Vehicles")
  Jz_kgm2: 0.058
  max_tilt_deg: 35
controller:
  type: flatness           # flatness | lqr_no_ff | pid | pid_ff | se3 | small_angle
simulation:
  physics_rate_hz: 1000
  control_rate_hz: 100
  laps: 2
  metrics_start_s: 5
  seed: 1
