#pragma once
// The inertia model used when a configuration changes the mass or the rotors without giving the
// inertia, and what follows from a vehicle's parameters. The named vehicles (`vehicle.preset`)
// are the files config/vehicles/*.yaml (io/vehicle_presets.h), each with its sources.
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
