#pragma once
// Limits on the commanded thrust acceleration, applied before the inverse map: the vertical
// (altitude) part keeps priority over the horizontal part, then the magnitude is clamped.

#include <cstdint>

#include "flatflight/core/types.h"
#include "flatflight/core/vehicle_params.h"

namespace flatflight {

struct LimitedAcceleration {
  Vec3 u_p_mps2 = Vec3::Zero();  ///< limited thrust acceleration, NED [m/s^2]
  std::uint32_t flags = 0;       ///< kThrustSaturated / kTiltSaturated of position_controller.h
};

/// Clamps u_p so that its tilt from straight up is at most max_tilt_rad and its magnitude lies
/// in [min_thrust_N, max_thrust_N] / mass_kg. Never yields a zero vector when min_thrust_N > 0.
LimitedAcceleration limit_thrust_acceleration(const Vec3& u_p_mps2, const VehicleParams& v);

}  // namespace flatflight
