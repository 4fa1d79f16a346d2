# The 2 m x 1 m rectangle at 1.5 m altitude with a stop at every corner, its segment times
# chosen by the planner (as fast as 1 m/s and 1.5 m/s^2 allow), flown in scenario paper.
#   flatflight plan --config config/rectangle.yaml          the planned times and peaks
#   flatflight fly --config config/rectangle.yaml --plot    the flight
#   bash scripts/rectangle.sh                               the README's top-view figure
trajectory:
  type: waypoints
  waypoints_ned_m:
    - {position_ned_m: [0, 0, -1.5], stop: true}
    - {position_ned_m: [2, 0, -1.5], stop: true}
    - {position_ned_m: [2, 1, -1.5], stop: true}
    - {position_ned_m: [0, 1, -1.5], stop: true}
    - {position_ned_m: [0, 0, -1.5], stop: true}
  time_allocation: fastest
  max_speed_mps: 1.0
  max_accel_mps2: 1.5
