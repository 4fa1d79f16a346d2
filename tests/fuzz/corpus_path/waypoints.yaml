2waypoints_ned_m:
  - [0, 0, -1]
  - {position_ned_m: [1, 0, -1.5], stop: true, hold_s: 0.5}
  - {position_ned_m: [1, 1, -1], velocity_ned_mps: [0, 1, 0]}
  - [0, 1, -1]
