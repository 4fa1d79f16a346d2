base_config:
  trajectory: {type: waypoints, corridor_m: 0.3}
set: [simulation.duration_s=6]
flights: 20
seed: 3
controllers: [flatness, pid]
failure: {max_error_m: 0.2}
parameters:
  vehicle.mass_kg: {dist: uniform, low: 0.8, high: 1.2, scale_base: true}
  environment.wind.mean_ned_mps: {dist: normal, mean: [0, 0, 0], std: [1, 1, 0], low: [-3, -3, 0], high: [3, 3, 0]}
  vehicle.motor_tau_s: {dist: log_uniform, low: 0.01, high: 0.05}
