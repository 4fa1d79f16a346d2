#include "flatflight/core/vehicle_params.h"

#include <Eigen/Cholesky>
#include <cmath>

#include "flatflight/core/errors.h"
#include "flatflight/core/validation.h"

namespace flatflight {

std::string VehicleParams::validate() const {
  if (auto m = first_error({check_positive("mass_kg", mass_kg),
                            check_positive("gravity_mps2", gravity_mps2),
                            check_nonnegative("min_thrust_N", min_thrust_N),
                            check_range("max_tilt_rad", max_tilt_rad, 1e-9, kPi / 2.0 - 1e-9,
                                        "must be in (0, pi/2)"),
                            check_positive("max_yaw_rate_radps", max_yaw_rate_radps),
                            check_positive("max_body_rate_radps", max_body_rate_radps)});
      !m.empty())
    return m;
  if (!inertia_b_kgm2.allFinite() || !inertia_b_kgm2.isApprox(inertia_b_kgm2.transpose()) ||
      inertia_b_kgm2.llt().info() != Eigen::Success)
    return "inertia_b_kgm2 is not allowed: it must be symmetric positive definite";
  if (auto m = rotors.validate(); !m.empty()) return "rotors: " + m;
  if (!(max_thrust_N > min_thrust_N))
    return rule_broken("max_thrust_N", max_thrust_N, "must be > min_thrust_N");
  if (!(max_thrust_N > mass_kg * gravity_mps2))
    return rule_broken("max_thrust_N", max_thrust_N,
                       "must exceed the weight mass_kg * gravity_mps2");
  return {};
}

void VehicleParams::check() const {
  if (auto m = validate(); !m.empty()) throw ConfigError("vehicle: " + m);
}

}  // namespace flatflight
