#include "flatflight/sim/airframe.h"

#include <cmath>
#include <sstream>

#include "flatflight/core/errors.h"
#include "flatflight/core/validation.h"

namespace flatflight::sim {

std::string AirframeParams::validate() const {
  if (rotors.size() < 4 || rotors.size() > static_cast<size_t>(kMaxRotors))
    return "rotors: " + std::to_string(rotors.size()) + " rotors is not allowed: need 4 to " +
           std::to_string(kMaxRotors);
  for (size_t i = 0; i < rotors.size(); ++i) {
    const std::string name = "rotors[" + std::to_string(i) + "]";
    if (!rotors[i].position_b_m.allFinite()) return name + ".position_b_m must be finite";
    if (rotors[i].spin != 1 && rotors[i].spin != -1)
      return rule_broken(name + ".spin", rotors[i].spin, "must be +1 or -1");
  }
  if (auto m = first_error({check_positive("kf_N_per_radps2", kf_N_per_radps2),
                            check_positive("km_Nm_per_radps2", km_Nm_per_radps2),
                            check_positive("motor_tau_s", motor_tau_s),
                            check_positive("max_speed_radps", max_speed_radps)});
      !m.empty())
    return m;
  return check_range("min_speed_radps", min_speed_radps, 0.0, max_speed_radps * (1.0 - 1e-12),
                     "must be >= 0 and < max_speed_radps");
}

double AirframeParams::max_thrust_N() const {
  return static_cast<double>(rotors.size()) * kf_N_per_radps2 * max_speed_radps * max_speed_radps;
}

double AirframeParams::min_thrust_N() const {
  return static_cast<double>(rotors.size()) * kf_N_per_radps2 * min_speed_radps * min_speed_radps;
}

const char* rotor_layout_names() {
  return "quad_plus, quad_x, hexa_plus, hexa_x, octo_plus, octo_x";
}

std::vector<Rotor> rotor_layout(const std::string& preset, double arm) {
  int n = 0;
  bool x = false;
  if (preset == "quad_plus")
    n = 4;
  else if (preset == "quad_x")
    n = 4, x = true;
  else if (preset == "hexa_plus")
    n = 6;
  else if (preset == "hexa_x")
    n = 6, x = true;
  else if (preset == "octo_plus")
    n = 8;
  else if (preset == "octo_x")
    n = 8, x = true;
  else
    throw ConfigError("vehicle.airframe = '" + preset + "' is not allowed: use one of " +
                      rotor_layout_names());
  if (!(std::isfinite(arm) && arm > 0.0)) {
    std::ostringstream s;
    s << "vehicle.arm_length_m = " << arm << " is not allowed: must be > 0";
    throw ConfigError(s.str());
  }
  std::vector<Rotor> rotors(static_cast<size_t>(n));
  const double offset = x ? kPi / n : 0.0;
  for (int k = 0; k < n; ++k) {
    const double az = offset + 2.0 * kPi * k / n;
    rotors[static_cast<size_t>(k)].position_b_m = Vec3(arm * std::cos(az), arm * std::sin(az), 0.0);
    rotors[static_cast<size_t>(k)].spin = (k % 2 == 0) ? 1 : -1;
  }
  return rotors;
}

}  // namespace flatflight::sim
