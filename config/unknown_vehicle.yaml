# A campaign on a vehicle the controller does not know (README, "A vehicle it does not know"):
# the racer on the aggressive figure eight (11.2 m/s) in scenario unknown, estimating the
# disturbance online, 1000 flights with what it does not know drawn at random:
#   flatflight campaign config/unknown_vehicle.yaml --out out/unknown_vehicle
# and the same flights without the estimation: config/unknown_vehicle_untold.yaml.
# The latency is the world's (the controller still predicts over 20 ms); the mass is the true
# vehicle's against the belief; each coefficient of the rotor aerodynamics is scaled on its
# own by 0-2.
set: [vehicle.preset=racer_5in, vehicle.attitude.type=quaternion,
      controller.thrust_lead_s=0.025, controller.rates_tilt_gain_per_s=15,
      controller.output=attitude_rates, trajectory.type=figure_eight, trajectory.alpha_m=5,
      trajectory.beta_m=5, trajectory.gamma_m=0, trajectory.lap_s=6.2832, scenario=unknown,
      controller.latency_compensation_s=0.02, controller.disturbance.enabled=true]
flights: 1000
seed: 1
controllers: [flatness]
parameters:
  environment.motion_capture.latency_s: {dist: uniform, low: 0, high: 0.05}  # 0-50 ms
  environment.mismatch.mass_fraction: {dist: uniform, low: -0.2, high: 0.2}  # mass +-20%
  environment.rotor_aero.rotor_drag_inplane: {dist: uniform, low: 0, high: 2, scale_base: true}
  environment.rotor_aero.rotor_drag_axial: {dist: uniform, low: 0, high: 2, scale_base: true}
  environment.rotor_aero.translational_lift_Ns2pm2: {dist: uniform, low: 0, high: 2, scale_base: true}
  environment.rotor_aero.parasitic_b_Ns2pm2: {dist: uniform, low: [0, 0, 0], high: [2, 2, 2],
                                             scale_base: true}
