#pragma once
// Limits on the commanded thrust acceleration, applied before the inverse map: first the tilt
// (the horizontal part is shortened until the direction is within max_tilt_rad of up), then
// the magnitude along that direction (scaled into [min_thrust_N, max_thrust_N] / mass_kg).

#include <cstdint>

#include "flatflight/core/flatness_map.h"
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

/// The yaw-rate command r [rad/s] clamped to +-max_yaw_rate_radps (flag kYawRateSaturated).
double limit_yaw_rate(double yaw_rate_radps, const VehicleParams& v, std::uint32_t& flags);

/// The inverse maps of eqs. (18)-(23) applied to a limited thrust acceleration at the measured
/// heading psi_rad: thrust, roll, pitch, and the yaw rate for the heading rate u_psi_radps with
/// the feed-forward pitch rate (0 when there is none). The yaw rate is clamped to
/// max_yaw_rate_radps (flag kYawRateSaturated). Where the map is singular (u_p ~ 0) the last
/// attitude is held at min_thrust_N and kFreeFallCommand is flagged: never NaN.
Command attitude_command(const Vec3& u_p_mps2, double psi_rad, double u_psi_radps,
                         double pitch_rate_radps, const VehicleParams& v, const Command& last,
                         std::uint32_t& flags);

}  // namespace flatflight
