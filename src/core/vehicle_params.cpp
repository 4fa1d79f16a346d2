#include "flatflight/core/vehicle_params.h"

#include <cmath>
#include <sstream>

#include "flatflight/core/errors.h"

namespace flatflight {
namespace {
std::string bad(const char* field, double value, const char* rule) {
  std::ostringstream s;
  s << field << " = " << value << " is not allowed: " << rule;
  return s.str();
}
}  // namespace

std::string VehicleParams::validate() const {
  if (!(std::isfinite(mass_kg) && mass_kg > 0.0)) return bad("mass_kg", mass_kg, "must be > 0");
  if (!(std::isfinite(gravity_mps2) && gravity_mps2 > 0.0))
    return bad("gravity_mps2", gravity_mps2, "must be > 0");
  if (!(std::isfinite(min_thrust_N) && min_thrust_N >= 0.0))
    return bad("min_thrust_N", min_thrust_N, "must be >= 0");
  if (!(std::isfinite(max_thrust_N) && max_thrust_N > min_thrust_N))
    return bad("max_thrust_N", max_thrust_N, "must be > min_thrust_N");
  if (max_thrust_N <= mass_kg * gravity_mps2)
    return bad("max_thrust_N", max_thrust_N, "must exceed the weight mass_kg * gravity_mps2");
  if (!(std::isfinite(max_tilt_rad) && max_tilt_rad > 0.0 && max_tilt_rad < kPi / 2.0))
    return bad("max_tilt_rad", max_tilt_rad, "must be in (0, pi/2)");
  if (!(std::isfinite(max_yaw_rate_radps) && max_yaw_rate_radps > 0.0))
    return bad("max_yaw_rate_radps", max_yaw_rate_radps, "must be > 0");
  return {};
}

void VehicleParams::check() const {
  if (auto m = validate(); !m.empty()) throw ConfigError("vehicle: " + m);
}

}  // namespace flatflight
