# The shipped robustness campaign (README, "Robustness campaigns"): the paper's experiment
# (config/paper.yaml, scenario paper) flown 1000 times per controller on randomised vehicles
# and conditions, the same draws for every controller.
#   flatflight campaign config/robustness.yaml --out out/robustness
# What the controller is told stays the base's: the mismatch keys are what it does not know
# (the true vehicle heavier or lighter, its rotors stronger or weaker); inertia and motor time
# constant change the vehicle (and the attitude loop designed for it); wind, motion-capture
# latency and noise change the world (the controller still predicts over the base's 20 ms).
base: paper.yaml
set: [environment.wind.enabled=true]
flights: 1000
seed: 1
controllers: [flatness, lqr_no_ff, pid, pid_ff, se3, small_angle]
parameters:
  environment.mismatch.mass_fraction: {dist: uniform, low: -0.3, high: 0.3}   # mass +-30%
  environment.mismatch.kf_fraction: {dist: uniform, low: -0.1, high: 0.1}     # thrust +-10%
  vehicle.Jx_kgm2: {dist: uniform, low: 0.5, high: 1.5, scale_base: true}     # inertia +-50%
  vehicle.Jy_kgm2: {dist: uniform, low: 0.5, high: 1.5, scale_base: true}
  vehicle.Jz_kgm2: {dist: uniform, low: 0.5, high: 1.5, scale_base: true}
  vehicle.motor_tau_s: {dist: log_uniform, low: 0.5, high: 2.0, scale_base: true}  # x0.5-2
  # Mean wind up to 5 m/s horizontally (each axis +-3.54 m/s), gusts up to 1 m/s.
  environment.wind.mean_ned_mps: {dist: uniform, low: [-3.54, -3.54, 0], high: [3.54, 3.54, 0]}
  environment.wind.gust_sigma_mps: {dist: uniform, low: 0, high: 1}
  environment.motion_capture.latency_s: {dist: uniform, low: 0, high: 0.04}  # 0-40 ms
  # Sensor noise x0-3 (each of the three scaled on its own).
  environment.motion_capture.position_sigma_m: {dist: uniform, low: 0, high: 3, scale_base: true}
  environment.motion_capture.velocity_sigma_mps: {dist: uniform, low: 0, high: 3, scale_base: true}
  environment.motion_capture.attitude_sigma_rad: {dist: uniform, low: 0, high: 3, scale_base: true}
