# A racer in a room: a 0.65 kg 5-inch quad through six gates of a 10 m x 6 m hall, facing along
# its path, segment times as fast as the vehicle allows and every gate-to-gate leg kept within
# 0.3 m of its straight line (corridor points inserted by the planner). Scenario fast (wind,
# 20 ms motion-capture latency, rotor drag), estimating the drag it was not told.
#   flatflight plan --config config/race_room.yaml    the plan's peaks, rotors included
#   flatflight fly --config config/race_room.yaml
# The rotors set the pace here: along the path the heading turns at each gate, and a quad's yaw
# torque is its rotors' drag (km / kf = 0.012 m), a fifth of what the turns would need at the
# pace its thrust and tilt allow (docs/planning.md, "Feasibility at the rotors").
scenario: fast
vehicle:
  preset: racer_5in
  mass_kg: 0.65
  max_yaw_rate_radps: 15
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
    - [0.5, 3, -1]    # start
    - [3, 1, -1.5]    # gate 1
    - [7, 1, -1.5]    # gate 2
    - [9.3, 3, -2]    # gate 3
    - [7, 5, -1.5]    # gate 4
    - [3, 5, -1.5]    # gate 5
    - [1.5, 3, -2]    # gate 6
    - [0.5, 3, -1]    # finish
  time_allocation: fastest
  corridor_m: 0.3
