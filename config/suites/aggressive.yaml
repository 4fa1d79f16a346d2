# The aggressive suite (`flatflight compare --suite aggressive`, README "Fast flight"): the
# racer on two 10-11 m/s paths, in scenario ideal and in scenario fast, with the flatness
# controller in each interface and the baselines. Each flight's configuration is the defaults
# with these overrides, in this order: `vehicle`, the path's, `scenario=NAME`,
# `controller.type`, `controller.output`, the controller's own, the scenario's, and the
# scenario's for that controller type.
#
# The vehicle: the racer with the quaternion attitude loop; the thrust lead is its motor time
# constant (20 ms) plus half of the 10 ms command period.
vehicle: [vehicle.preset=racer_5in, vehicle.attitude.type=quaternion,
          controller.thrust_lead_s=0.025, controller.rates_tilt_gain_per_s=15]
paths:
  - name: figure eight 5 m at 11.2 m/s
    set: [trajectory.type=figure_eight, trajectory.alpha_m=5, trajectory.beta_m=5,
          trajectory.gamma_m=0, trajectory.lap_s=6.2832]
  - name: circle 5 m at 10 m/s
    set: [trajectory.type=circle, trajectory.radius_m=5, trajectory.period_s=3.1416]
# Scenario fast as the racer's user would know it: the 20 ms latency, and for the flatness
# controller rotor drag 0.15 / 0.15 / 0.05 N/(m/s) over 0.8 kg and airframe drag
# rho C_d A / (2 m) = 1.225 * 0.01 / 1.6, with thrust adaptation.
scenarios:
  - name: ideal
  - name: fast
    set: [controller.latency_compensation_s=0.02]
    set_for:
      flatness: ["controller.drag_compensation_b_per_s=[0.1875, 0.1875, 0.0625]",
                 controller.drag_compensation_quadratic_per_m=0.00765625,
                 controller.thrust_adaptation_gain=10]
# The flatness controller in each interface, then the baselines (attitude_yaw_rate only). The
# PID family is tuned for the racer by its own rule: each takes the bandwidth of 2, 2.5, ...,
# 5 rad/s with the smallest sum of the four rms errors of this suite and no divergence (pid_ff
# 4, pid 3.5; se3 2.5, the only one at which it flies the figure eight).
controllers:
  - {label: flatness attitude_rates, type: flatness, output: attitude_rates}
  - {label: flatness rates, type: flatness, output: rates}
  - {label: flatness attitude_yaw_rate, type: flatness, output: attitude_yaw_rate}
  - {label: pid_ff, type: pid_ff, output: attitude_yaw_rate,
     set: [controller.pid.bandwidth_radps=4]}
  - {label: se3, type: se3, output: attitude_yaw_rate, set: [controller.pid.bandwidth_radps=2.5]}
  - {label: pid, type: pid, output: attitude_yaw_rate, set: [controller.pid.bandwidth_radps=3.5]}
  - {label: lqr_no_ff, type: lqr_no_ff, output: attitude_yaw_rate}
