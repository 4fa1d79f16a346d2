#include "flatflight/sim/vehicle_presets.h"

#include <cmath>
#include <limits>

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

namespace {

// One quad preset: its numbers as the header lists them. Inertia NaN: the point-mass model.
struct QuadPreset {
  const char* name;
  double mass_kg, Jx_kgm2, Jy_kgm2, Jz_kgm2, arm_m, kf, km, motor_tau_s, min_speed_radps,
      max_speed_radps, bandwidth_radps, max_tilt_deg, max_yaw_rate_radps, max_body_rate_radps,
      yaw_rate_bandwidth_radps;
};
constexpr double kModel = std::numeric_limits<double>::quiet_NaN();
constexpr double kRacerKf = 9.8 / (3000.0 * 3000.0);  // 9.8 N per rotor at 3000 rad/s
constexpr QuadPreset kQuadPresets[] = {
    {"racer_5in", 0.8, kModel, kModel, kModel, 0.11, kRacerKf, 0.012 * kRacerKf, 0.02, 300.0,
     3000.0, 25.0, 70.0, 10.0, 20.0, 15.0},
    {"crazyflie", 0.03, 1.657e-5, 1.666e-5, 2.926e-5, 0.043, 2.3e-8, 7.8e-11, 0.05, 0.0, 2500.0,
     10.0, 35.0, 3.0, 6.0, 6.0},
    {"hummingbird", 0.5, 3.65e-3, 3.68e-3, 7.03e-3, 0.17, 5.57e-6, 1.36e-7, 0.005, 0.0, 1500.0,
     20.0, 35.0, 3.0, 6.0, 6.0},
};

}  // namespace

VehicleModel vehicle_preset(const std::string& name) {
  VehicleModel v = default_hexacopter();
  v.preset = name;
  if (name == "hexa_paper") return v;
  for (const QuadPreset& q : kQuadPresets) {
    if (name != q.name) continue;
    v.body.mass_kg = q.mass_kg;
    v.airframe.rotors = rotor_layout("quad_x", q.arm_m);
    v.airframe.kf_N_per_radps2 = q.kf;
    v.airframe.km_Nm_per_radps2 = q.km;
    v.airframe.motor_tau_s = q.motor_tau_s;
    v.airframe.min_speed_radps = q.min_speed_radps;
    v.airframe.max_speed_radps = q.max_speed_radps;
    v.attitude.bandwidth_radps = q.bandwidth_radps;
    v.max_tilt_rad = q.max_tilt_deg * kDegToRad;
    v.max_yaw_rate_radps = q.max_yaw_rate_radps;
    v.max_body_rate_radps = q.max_body_rate_radps;
    v.attitude.yaw_rate_bandwidth_radps = q.yaw_rate_bandwidth_radps;
    if (std::isnan(q.Jx_kgm2)) {
      set_point_mass_inertia(v.body, v.airframe.rotors);
    } else {
      v.body.Jx_kgm2 = q.Jx_kgm2;
      v.body.Jy_kgm2 = q.Jy_kgm2;
      v.body.Jz_kgm2 = q.Jz_kgm2;
      v.body.Jxz_kgm2 = 0.0;
    }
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
