trajectory:
  type: waypoints
  time_allocation: fastest
  max_speed_mps: 1.5
  corridor_m: 0.05
