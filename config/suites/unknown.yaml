# A vehicle the controller does not know (`flatflight compare --suite unknown`, README "A
# vehicle it does not know"): the aggressive suite's racer and paths in scenario unknown (the
# rotor aerodynamics, environment.h, and 10% more mass than believed, in fast's wind and
# motion capture), told nothing, told the linear drag of scenario fast, or estimating the
# disturbance online (controller.disturbance, its bandwidth and lag derived from the vehicle);
# and scenario fast with the estimation in place of what the aggressive suite tells it. Each
# flight's configuration is built as in the aggressive suite.
vehicle: [vehicle.preset=racer_5in, vehicle.attitude.type=quaternion,
          controller.thrust_lead_s=0.025, controller.rates_tilt_gain_per_s=15]
paths:
  - name: figure eight 5 m at 11.2 m/s
    set: [trajectory.type=figure_eight, trajectory.alpha_m=5, trajectory.beta_m=5,
          trajectory.gamma_m=0, trajectory.lap_s=6.2832]
  - name: circle 5 m at 10 m/s
    set: [trajectory.type=circle, trajectory.radius_m=5, trajectory.period_s=3.1416]
scenarios:
  - name: unknown, told nothing
    set: [scenario=unknown, controller.latency_compensation_s=0.02]
  - name: unknown, told fast's drag
    set: [scenario=unknown, controller.latency_compensation_s=0.02]
    set_for:
      flatness: ["controller.drag_compensation_b_per_s=[0.1875, 0.1875, 0.0625]",
                 controller.drag_compensation_quadratic_per_m=0.00765625,
                 controller.thrust_adaptation_gain=10]
  - name: unknown, estimating
    set: [scenario=unknown, controller.latency_compensation_s=0.02]
    set_for:
      flatness: [controller.disturbance.enabled=true]
  - name: unknown, estimating and told fast's drag
    set: [scenario=unknown, controller.latency_compensation_s=0.02]
    set_for:
      flatness: [controller.disturbance.enabled=true,
                 "controller.drag_compensation_b_per_s=[0.1875, 0.1875, 0.0625]",
                 controller.drag_compensation_quadratic_per_m=0.00765625,
                 controller.thrust_adaptation_gain=10]
  # What `flatflight identify` fits from 30 s of the racer in scenario unknown (a figure eight
  # 4 m x 4 m x 1.5 m of lap 8 s; README): the linear drag, with thrust adaptation for the mass.
  - name: unknown, told what identify fitted
    set: [scenario=unknown, controller.latency_compensation_s=0.02]
    set_for:
      flatness: ["controller.drag_compensation_b_per_s=[0.264, 0.2908, 0.4549]",
                 controller.thrust_adaptation_gain=10]
  - name: unknown, estimating and told what identify fitted
    set: [scenario=unknown, controller.latency_compensation_s=0.02]
    set_for:
      flatness: [controller.disturbance.enabled=true,
                 "controller.drag_compensation_b_per_s=[0.264, 0.2908, 0.4549]",
                 controller.thrust_adaptation_gain=10]
  - name: fast, estimating, told nothing
    set: [scenario=fast, controller.latency_compensation_s=0.02]
    set_for:
      flatness: [controller.disturbance.enabled=true]
controllers:
  - {label: flatness attitude_rates, type: flatness, output: attitude_rates}
  - {label: flatness rates, type: flatness, output: rates}
  - {label: flatness attitude_yaw_rate, type: flatness, output: attitude_yaw_rate}
  - {label: pid_ff, type: pid_ff, output: attitude_yaw_rate,
     set: [controller.pid.bandwidth_radps=4]}
