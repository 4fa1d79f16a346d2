#include "flatflight/sim/vehicle_presets.h"

#include <cmath>

#include "flatflight/core/errors.h"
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

VehicleModel vehicle_preset(const std::string& name) {
  VehicleModel v = default_hexacopter();
  v.preset = name;
  if (name == "hexa_paper") return v;
  if (name == "racer_5in") {
    v.body.mass_kg = 0.8;
    v.airframe.rotors = rotor_layout("quad_x", 0.11);
    v.airframe.kf_N_per_radps2 = 9.8 / (3000.0 * 3000.0);
    v.airframe.km_Nm_per_radps2 = 0.012 * v.airframe.kf_N_per_radps2;
    v.airframe.motor_tau_s = 0.02;
    v.airframe.min_speed_radps = 300.0;
    v.airframe.max_speed_radps = 3000.0;
    v.max_tilt_rad = 70.0 * kDegToRad;
    v.max_yaw_rate_radps = 10.0;
    v.attitude.bandwidth_radps = 25.0;
    set_point_mass_inertia(v.body, v.airframe.rotors);
    return v;
  }
  if (name == "crazyflie") {
    v.body.mass_kg = 0.03;
    v.body.Jx_kgm2 = 1.657e-5;
    v.body.Jy_kgm2 = 1.666e-5;
    v.body.Jz_kgm2 = 2.926e-5;
    v.body.Jxz_kgm2 = 0.0;
    v.airframe.rotors = rotor_layout("quad_x", 0.043);
    v.airframe.kf_N_per_radps2 = 2.3e-8;
    v.airframe.km_Nm_per_radps2 = 7.8e-11;
    v.airframe.motor_tau_s = 0.05;
    v.airframe.min_speed_radps = 0.0;
    v.airframe.max_speed_radps = 2500.0;
    v.attitude.bandwidth_radps = 10.0;
    return v;
  }
  if (name == "hummingbird") {
    v.body.mass_kg = 0.5;
    v.body.Jx_kgm2 = 3.65e-3;
    v.body.Jy_kgm2 = 3.68e-3;
    v.body.Jz_kgm2 = 7.03e-3;
    v.body.Jxz_kgm2 = 0.0;
    v.airframe.rotors = rotor_layout("quad_x", 0.17);
    v.airframe.kf_N_per_radps2 = 5.57e-6;
    v.airframe.km_Nm_per_radps2 = 1.36e-7;
    v.airframe.motor_tau_s = 0.005;
    v.airframe.min_speed_radps = 0.0;
    v.airframe.max_speed_radps = 1500.0;
    v.attitude.bandwidth_radps = 20.0;
    return v;
  }
  throw ConfigError("vehicle.preset = '" + name + "' is not allowed: use one of " +
                    vehicle_preset_names());
}

const char* vehicle_preset_names() { return "hexa_paper, racer_5in, crazyflie, hummingbird"; }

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
