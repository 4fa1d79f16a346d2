#include "flatflight/sim/vehicle_presets.h"

#include <cmath>

#include "flatflight/core/rotation.h"

namespace flatflight::sim {

void set_point_mass_inertia(RigidBodyParams& body, const std::vector<Rotor>& rotors) {
  const double m = body.mass_kg;
  const double m_r = 0.4 * m / static_cast<double>(rotors.size());
  double arm = 0.0;
  Mat3 J = Mat3::Zero();
  for (const Rotor& r : rotors) {
    const Mat3 S = skew(r.position_b_m);
    J += m_r * S.transpose() * S;
    arm += r.position_b_m.head<2>().norm() / static_cast<double>(rotors.size());
  }
  J += 0.4 * 0.6 * m * (0.5 * arm) * (0.5 * arm) * Mat3::Identity();
  body.Jx_kgm2 = J(0, 0);
  body.Jy_kgm2 = J(1, 1);
  body.Jz_kgm2 = J(2, 2);
  body.Jxz_kgm2 = 0.0;
}

VehicleDerived derived_quantities(const VehicleModel& v) {
  VehicleDerived d;
  const double weight = v.body.mass_kg * v.body.gravity_mps2;
  const double n = static_cast<double>(v.airframe.rotors.size());
  d.thrust_to_weight = v.airframe.max_thrust_N() / weight;
  d.hover_speed_radps = std::sqrt(weight / (n * v.airframe.kf_N_per_radps2));
  d.hover_thrust_fraction = weight / v.airframe.max_thrust_N();
  d.hover_speed_fraction = d.hover_speed_radps / v.airframe.max_speed_radps;
  return d;
}

}  // namespace flatflight::sim
