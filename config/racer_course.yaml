# A user's course at race speed: the racer through seven waypoints of a 24 m x 12 m loop, up to
# 12 m/s and 57 deg of tilt, segment times by the planner, in scenario fast (wind, 20 ms of
# motion-capture latency, rotor drag) and told none of the drag: the disturbance estimation
# flies against it. The rates interface is the one PX4 flies as sent over MAVLink (with an
# attitude it drops the roll and pitch rates: docs/offboard.md), with its lead for the torque
# MAVLink cannot carry.
#   flatflight plan --config config/racer_course.yaml        the plan and its peaks
#   flatflight fly --config config/racer_course.yaml         the flight in one process
#   flatflight sitl --config config/racer_course.yaml &      the same through MAVLink
#   flatflight offboard --config config/racer_course.yaml --arm
scenario: fast
vehicle:
  preset: racer_5in
  attitude: {type: quaternion}
controller:
  output: rates
  rates_lead_s: auto
  rates_tilt_gain_per_s: 15
  thrust_lead_s: auto
  disturbance: {enabled: true}
trajectory:
  type: waypoints
  heading: along_path
  waypoints_ned_m:
    - [0, 0, -2]
    - [12, 0, -2]
    - [18, 6, -3]
    - [12, 12, -2]
    - [0, 12, -2]
    - [-6, 6, -3]
    - [0, 0, -2]
  time_allocation: fastest
  max_speed_mps: 12
  max_accel_mps2: 15
