#include "flatflight/sim/airframe.h"

#include <Eigen/SVD>
#include <algorithm>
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
  if (auto m = first_error(
          {check_range("kf_N_per_radps2", kf_N_per_radps2, 1e-12, 1.0, "must be in [1e-12, 1]"),
           check_range("km_Nm_per_radps2", km_Nm_per_radps2, 1e-14, 1.0, "must be in [1e-14, 1]"),
           check_range("motor_tau_s", motor_tau_s, 1e-4, 10.0, "must be in [1e-4, 10] s"),
           check_range("max_speed_radps", max_speed_radps, 1.0, 1e5,
                       "must be in [1, 1e5] rad/s (about 1 million rpm)")});
      !m.empty())
    return m;
  if (auto m = check_range("min_speed_radps", min_speed_radps, 0.0, max_speed_radps * (1.0 - 1e-12),
                           "must be >= 0 and < max_speed_radps");
      !m.empty())
    return m;
  // The rotors must be able to make any collective thrust, roll, pitch and yaw moment: the
  // allocation matrix (thrust, roll, pitch, yaw rows) must have rank 4, judged on its rows
  // scaled to unit size so that the arm length and km / kf do not matter.
  const double arm = [&] {
    double a = 0.0;
    for (const auto& r : rotors) a = std::max(a, r.position_b_m.head<2>().norm());
    return a;
  }();
  if (!(arm > 0.0) || !std::isfinite(arm))
    return "rotors: every rotor sits on the body z axis: they cannot make roll or pitch moments";
  Eigen::MatrixXd A(4, static_cast<Eigen::Index>(rotors.size()));
  for (size_t i = 0; i < rotors.size(); ++i) {
    const auto& r = rotors[i];
    A.col(static_cast<Eigen::Index>(i)) << 1.0, -r.position_b_m.y() / arm, r.position_b_m.x() / arm,
        -r.spin;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A);
  const auto sv = svd.singularValues();
  if (sv(3) < 1e-6 * sv(0))
    return "rotors: this layout cannot make every combination of thrust, roll, pitch and yaw "
           "moment (the allocation matrix has rank < 4: rotors at the same place, all on one "
           "line, or spins that do not balance); place them around the centre with alternating "
           "spins";
  return {};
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

std::span<const EnumName<AirframeParams::MixerPriority>> enum_names(AirframeParams::MixerPriority) {
  using P = AirframeParams::MixerPriority;
  static constexpr EnumName<P> kNames[] = {{P::kThrustFirst, "thrust_first"},
                                           {P::kAirmode, "airmode"}};
  return kNames;
}

}  // namespace flatflight::sim
