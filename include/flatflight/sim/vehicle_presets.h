#pragma once
// Named vehicles (`vehicle.preset`) and the inertia model used when a configuration changes the
// mass or the rotors without giving the inertia.
//
// Presets (inertia, rotor constants and motor lag as their sources give them):
//   hexa_paper   the default: a MikroKopter-class hexacopter, 1.5 kg, hexa_x with 0.3 m arms
//                (the paper's vehicle class; the paper gives no numbers)
//   racer_5in    a 5-inch racing quad: 0.8 kg, quad_x with 0.11 m arms, 3000 rad/s top speed
//                giving 39 N (thrust-to-weight 5), 20 ms motors, 70 deg tilt, 10 rad/s yaw
//                rate; inertia from the point-mass model below (no measured value)
//   crazyflie    Bitcraze Crazyflie 2: 30 g, quad_x with 0.043 m arms, kf 2.3e-8, km 7.8e-11,
//                2500 rad/s (the rotor parameters RotorPy uses); inertia 1.657e-5 / 1.666e-5 /
//                2.926e-5 kg m^2 as measured by Foerster (ETH 2015), because RotorPy's
//                1.43e-5 / 1.43e-5 / 2.89e-5 break the triangle inequality (Jz > Jx + Jy: no
//                rigid body has them); motor lag 50 ms assumed
//   hummingbird  AscTec Hummingbird as in RotorPy: 0.5 kg, inertia 3.65e-3 / 3.68e-3 /
//                7.03e-3 kg m^2, kf 5.57e-6, km 1.36e-7, quad_x with 0.17 m arms, 5 ms motors,
//                0-1500 rad/s
//
// Point-mass inertia model: 40% of the mass sits at the rotor hubs (motors, propellers, arm
// ends), 60% in a central solid sphere of radius half the mean arm length:
//   J = sum_i m_r ([r_i]x^T [r_i]x) + 0.4 m_c (arm / 2)^2 I,  m_r = 0.4 m / N,  m_c = 0.6 m.
// On the presets with measured inertia it is within 20% (hexa_paper: 0.035 / 0.035 / 0.062
// against 0.030 / 0.030 / 0.058; hummingbird: 0.0038 / 0.0038 / 0.0067 against 0.00365 /
// 0.00368 / 0.00703).

#include <string>

#include "flatflight/sim/simulator.h"

namespace flatflight::sim {

/// The named vehicle; throws ConfigError naming the allowed presets for an unknown name.
VehicleModel vehicle_preset(const std::string& name);
/// "hexa_paper, racer_5in, crazyflie, hummingbird".
const char* vehicle_preset_names();

/// Jx, Jy, Jz (and Jxz = 0) of the point-mass model for this mass and these rotors.
void set_point_mass_inertia(RigidBodyParams& body, const std::vector<Rotor>& rotors);

/// What follows from a vehicle's parameters, for `flatflight config`.
struct VehicleDerived {
  double thrust_to_weight = 0.0;       ///< max thrust / weight
  double hover_speed_radps = 0.0;      ///< rotor speed that holds the weight, equal rotors [rad/s]
  double hover_thrust_fraction = 0.0;  ///< weight / max thrust (hover throttle, thrust-linear)
  double hover_speed_fraction = 0.0;   ///< hover speed / max speed (hover throttle, speed-linear)
};
VehicleDerived derived_quantities(const VehicleModel& v);

}  // namespace flatflight::sim
