trajectory:
  type: waypoints
  waypoints_ned_m: [[0, 0, -1], [1, 0, -1], [1, 1, -1]]
  segment_s: [2, 2]
  heading: rate
  heading_rate_radps: 0.2
vehicle:
  rotors:
    - {position_b_m: [0.2, 0.2, 0], spin: 1}
    - {position_b_m: [-0.2, 0.2, 0], spin: -1}
    - {position_b_m: [-0.2, -0.2, 0], spin: 1}
    - {position_b_m: [0.2, -0.2, 0], spin: -1}
