# PX4 SITL's SIH quadrotor (airframe 10040), flown by `flatflight offboard`, and the same
# vehicle in the same world for `flatflight sitl` and `flatflight fly` (README, "Against real
# PX4"). The vehicle is config/vehicles/px4_sih.yaml. SIH's world has a drag of SIH_KDV = 1 N
# per m/s in every direction on its 1 kg (simulator_sih/sih.cpp: F = -KDV v): flown without it
# the error grows with the speed (0.096 m rms on the paper's eight with motion capture against
# PX4, 0.0996 against the sitl in this world); told it, 0.035 and 0.013.
#   flatflight offboard --config config/px4_sih.yaml --connect udpin://0.0.0.0:14540 --arm
#   flatflight sitl --config config/px4_sih.yaml --estimate gps
vehicle:
  preset: px4_sih
controller:
  drag_compensation_b_per_s: [1, 1, 1]  # SIH_KDV / SIH_MASS, isotropic: the same in body axes
  # PX4's attitude loop lags about 2 zeta / w = 0.25 s; 0.15 s ahead measured best in fly
  # (lap 7.5 s: 0.108 -> 0.036 m rms) and helped against PX4 SIH (0.167 -> 0.099).
  tilt_lead_s: 0.15
# What only the simulators fly: SIH's world (no wind, no mismatch; its drag linear and
# isotropic), motion capture as the sitl serves it.
scenario: ideal
environment:
  drag:
    enabled: true
    rotor_drag_b_Nspm: [1, 1, 1]
    body_cda_m2: 0
  motion_capture:
    enabled: true
link:
  end: land  # PX4 refuses hold without GPS (flying on motion capture alone)
  # On GPS, EKF2 reports a velocity 0.3 m/s away from its own position's rate: fly on the
  # positions' (0.19 -> 0.058 m rms against PX4 SIH's reported state; no effect on mocap).
  velocity_from_position: true
