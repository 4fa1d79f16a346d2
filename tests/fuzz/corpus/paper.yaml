scenario: paper
vehicle: {mass_kg: 1.5, airframe: hexa_x, attitude: {rate_hz: 500}}
trajectory: {type: figure_eight, heading: rotating, lap_s: 15}
controller: {type: flatness, q_position: [16, 16, 25], pid: {bandwidth_radps: 2.5}}
environment: {wind: {enabled: true, mean_ned_mps: [0.1, 0, 0]}}
simulation: {laps: 2, seed: 1}
