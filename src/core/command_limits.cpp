#include "flatflight/core/command_limits.h"

#include <algorithm>
#include <cmath>

#include "flatflight/core/position_controller.h"

namespace flatflight {

LimitedAcceleration limit_thrust_acceleration(const Vec3& u_p, const VehicleParams& v) {
  LimitedAcceleration out;
  const double a_min = v.min_thrust_N / v.mass_kg;
  const double a_max = v.max_thrust_N / v.mass_kg;
  // Upward component (NED: up is -down). The thrust must point up by at least cos(max_tilt).
  double up = -u_p.z();
  Eigen::Vector2d horizontal = u_p.head<2>();
  const double min_up = a_min * std::cos(v.max_tilt_rad);
  if (up < min_up) {
    up = min_up;
    out.flags |= kThrustSaturated;
  }
  const double max_h = up * std::tan(v.max_tilt_rad);
  const double h = horizontal.norm();
  if (h > max_h) {
    horizontal *= max_h / h;
    out.flags |= kTiltSaturated;
  }
  Vec3 limited(horizontal.x(), horizontal.y(), -up);
  const double norm = limited.norm();
  if (norm > a_max) {
    // Keep the (tilt-limited) direction and scale the magnitude: the path bends the way it
    // was asked to, only less; shrinking the horizontal part alone would turn it.
    limited *= a_max / norm;
    out.flags |= kThrustSaturated;
  } else if (norm < a_min) {
    limited *= a_min / std::max(norm, 1e-12);
    out.flags |= kThrustSaturated;
  }
  out.u_p_mps2 = limited;
  return out;
}

double limit_yaw_rate(double r, const VehicleParams& v, std::uint32_t& flags) {
  if (std::abs(r) <= v.max_yaw_rate_radps) return r;
  flags |= kYawRateSaturated;
  return std::copysign(v.max_yaw_rate_radps, r);
}

Command attitude_command(const Vec3& u_p, double psi, double u_psi, double pitch_rate,
                         const VehicleParams& v, const Command& last, std::uint32_t& flags) {
  const ThrustAttitude att = thrust_attitude_from_acceleration(u_p, psi, v.mass_kg);
  Command c;
  if (att.status != MapStatus::kOk) {
    flags |= kFreeFallCommand;
    c = last;
    c.thrust_N = v.min_thrust_N;
    return c;
  }
  c.thrust_N = std::clamp(att.thrust_N, v.min_thrust_N, v.max_thrust_N);
  c.roll_rad = att.roll_rad;
  c.pitch_rad = att.pitch_rad;
  c.yaw_rate_radps =
      limit_yaw_rate(yaw_rate_command(u_psi, att.roll_rad, att.pitch_rad, pitch_rate), v, flags);
  return c;
}

}  // namespace flatflight
