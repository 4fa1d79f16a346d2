#pragma once
// Tilt-prioritised attitude control (Brescianini, Hehn & D'Andrea, ETH report 2013; the shape
// of PX4's AttitudeControl): the attitude error is split into a tilt (reduced attitude) and a
// yaw, each driven by its own gain, so that a slow yaw never delays the thrust direction.
//
// With q_e = q_ib^-1 q_ib_d = (w, x, y, z) the error in the current body frame, written as
// q_e = q_xy (x) q_z with q_z about body z and q_xy without a z component:
//   q_xy = (w^2 + z^2, w x - y z, w y + x z, 0) / n,   q_z = (w, 0, 0, z) / n,   n = sqrt(w^2 +
//   z^2)
// and the body-rate setpoint [rad/s]
//   omega_sp = 2 k_tilt (q_xy.x, q_xy.y, 0) + 2 k_yaw sign(w) (0, 0, q_z.z).
// q_xy is even in q_e, so the tilt always turns the short way; sign(w) picks the short yaw (no
// unwinding). At a tilt error of 180 deg (n = 0) the yaw is left alone and the tilt turns
// about the error's own (horizontal) axis. For small errors omega_sp = (k_tilt e_x, k_tilt e_y,
// k_yaw e_z), e the rotation vector of q_e.

#include <Eigen/Geometry>

#include "flatflight/core/types.h"

namespace flatflight {

/// Precondition: unit quaternions, gains >= 0.
Vec3 tilt_prioritized_rate_setpoint(const Eigen::Quaterniond& q_ib,
                                    const Eigen::Quaterniond& q_ib_d, double k_tilt_per_s,
                                    double k_yaw_per_s);

/// A body-frame vector of the desired attitude (a feed-forward rate) in the current body
/// frame: R(q_ib^-1 q_ib_d) v.
Vec3 desired_to_current_body(const Eigen::Quaterniond& q_ib, const Eigen::Quaterniond& q_ib_d,
                             const Vec3& v_desired_body);

}  // namespace flatflight
