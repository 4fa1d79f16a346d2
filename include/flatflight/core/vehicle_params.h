#pragma once
// What the position controller knows of the vehicle: its mass and inertia and the limits of the
// commands it may send to the on-board controller.

#include <string>

#include "flatflight/core/rotor_limits.h"
#include "flatflight/core/types.h"

namespace flatflight {

/// Defaults: a MikroKopter-class hexacopter (the paper's vehicle class; the paper gives no
/// numbers). 1.5 kg take-off mass; six 10-inch rotors at about 7 N each give 42 N, a
/// thrust-to-weight ratio of 2.85; 35 deg tilt limit as in typical indoor firmware settings.
struct VehicleParams {
  double mass_kg = 1.5;                    ///< take-off mass [kg]
  double gravity_mps2 = 9.80665;           ///< gravity, +down [m/s^2]
  double max_thrust_N = 42.0;              ///< largest collective thrust [N]
  double min_thrust_N = 1.0;               ///< smallest collective thrust commanded [N]
  double max_tilt_rad = 35.0 * kDegToRad;  ///< largest angle between body -z and up [rad]
  double max_yaw_rate_radps = 3.0;         ///< largest yaw-rate command [rad/s]
  /// Largest roll and pitch rate command in the attitude_rates and rates modes [rad/s].
  double max_body_rate_radps = 6.0;
  /// Inertia about the centre of mass, FRD axes [kg m^2]: for the feed-forward torque.
  Mat3 inertia_b_kgm2 = Vec3(0.030, 0.030, 0.058).asDiagonal();
  /// The rotors, for a check of the path at each rotor (unknown by default: a controller does
  /// not need them; sim::VehicleModel::controller_view fills them from the airframe).
  RotorLimits rotors;

  /// Empty when valid, otherwise a message naming the field, its value and the rule.
  std::string validate() const;
  /// Throws ConfigError with validate()'s message.
  void check() const;
};

}  // namespace flatflight
