set: [controller.output=attitude_rates, vehicle.attitude.type=quaternion]
flights: 5
max_attempts: 3
parameters:
  scenario: {dist: choice, values: [ideal, paper, fast]}
  environment.mismatch.kf_fraction: {dist: normal, mean: 0, std: 0.05, low: -0.1, high: 0.1}
