#pragma once
// Rotor layout and rotor/motor constants. Each rotor i at r_i (body FRD) produces thrust
// f_i = kf w_i^2 along body -z and a reaction torque -s_i km w_i^2 about body z, where
// s_i = +1 for a rotor spinning clockwise seen from above (its angular velocity along +z_b,
// down) and -1 for counter-clockwise. Motors follow w' = (w_cmd - w) / tau within
// [w_min, w_max].

#include <Eigen/Core>
#include <string>
#include <vector>

#include "flatflight/core/enum_names.h"
#include "flatflight/core/flight_log.h"
#include "flatflight/core/types.h"

namespace flatflight::sim {

struct Rotor {
  Vec3 position_b_m = Vec3::Zero();  ///< rotor hub in the body frame (FRD) [m]
  int spin = 1;                      ///< +1 clockwise seen from above, -1 counter-clockwise
};

/// Defaults: 10x4.5-inch rotors of a MikroKopter-class hexacopter, about 7 N each at
/// 900 rad/s (8600 rpm): kf = 7 / 900^2; km / kf = 0.016 m (typical of APC-style props);
/// motor time constant 30 ms (brushless with ~1 kg-class props).
struct AirframeParams {
  std::vector<Rotor> rotors;           ///< 4 to kMaxRotors rotors
  double kf_N_per_radps2 = 8.642e-6;   ///< thrust coefficient [N/(rad/s)^2]
  double km_Nm_per_radps2 = 1.383e-7;  ///< drag-torque coefficient [N m/(rad/s)^2]
  double motor_tau_s = 0.03;           ///< first-order motor time constant [s]
  double min_speed_radps = 100.0;      ///< idle speed [rad/s]
  double max_speed_radps = 900.0;      ///< top speed [rad/s]
  /// What the mixer gives up first when a rotor would leave its range (mixer.h).
  enum class MixerPriority { kThrustFirst, kAirmode };
  MixerPriority mixer = MixerPriority::kThrustFirst;
  std::string validate() const;
  /// Largest collective thrust [N] with every rotor at top speed.
  double max_thrust_N() const;
  double min_thrust_N() const;
};

std::span<const EnumName<AirframeParams::MixerPriority>> enum_names(AirframeParams::MixerPriority);

/// Named layouts: "quad_plus", "quad_x", "hexa_plus", "hexa_x", "octo_plus", "octo_x". Rotor k
/// sits at azimuth offset + 2 pi k / N from body x towards body y (plus: offset 0, x: pi / N),
/// spins alternating starting clockwise. Throws ConfigError for an unknown name.
std::vector<Rotor> rotor_layout(const std::string& preset, double arm_length_m);

/// The preset names, for messages.
const char* rotor_layout_names();

}  // namespace flatflight::sim
