vehicle:
  preset: racer_5in
  mass_kg: 0.9
controller:
  latency_compensation_s: 0.02
trajectory:
  type: waypoints
  heading: along_path
