#pragma once
// Rotations between the body frame (FRD) and the inertial frame (NED); see docs/notation.md.

#include "flatflight/core/types.h"

namespace flatflight {

/// ZYX Euler angles [rad]: yaw psi, then pitch theta, then roll phi.
struct EulerAngles {
  double roll_rad = 0.0;   ///< phi [rad]
  double pitch_rad = 0.0;  ///< theta [rad]
  double yaw_rad = 0.0;    ///< psi [rad]
};

/// R_ib = Rz(psi) Ry(theta) Rx(phi): body-to-inertial rotation, the paper's eq. (5) (active
/// rotations; the printed eqs. (2)-(4) are the transposed, passive matrices).
Mat3 rotation_ib(const EulerAngles& e);

/// Rz(psi): rotation about the inertial down axis.
Mat3 rotation_z(double psi_rad);
/// The same from cos(psi) and sin(psi) already at hand.
Mat3 rotation_z(double cos_psi, double sin_psi);

/// Inverse of rotation_ib for pitch in (-pi/2, pi/2); roll and yaw in (-pi, pi].
EulerAngles euler_from_rotation(const Mat3& R_ib);
/// Its angles one by one (each exactly as euler_from_rotation gives it), for a caller that
/// needs only some: roll = atan2(R21, R22), pitch = -asin(R20), yaw = atan2(R10, R00).
double roll_from_rotation(const Mat3& R_ib);
double pitch_from_rotation(const Mat3& R_ib);
double yaw_from_rotation(const Mat3& R_ib);

/// Euler-angle rates from body rates, the paper's eq. (11). Precondition: cos(theta) != 0.
Vec3 euler_rates_from_body_rates(const EulerAngles& e, const Vec3& omega_b_radps);

/// Body rates from Euler-angle rates, the inverse of eq. (11) (defined for every attitude).
Vec3 body_rates_from_euler_rates(const EulerAngles& e, const Vec3& euler_rates_radps);

/// Tilt of the body z axis from the inertial down axis for ZYX roll and pitch:
/// acos(cos(roll) cos(pitch)) [rad], in [0, pi].
double tilt_rad(double roll_rad, double pitch_rad);

/// Wraps an angle to (-pi, pi].
double wrap_angle(double angle_rad);

/// Skew-symmetric matrix [v]x with [v]x w = v x w.
Mat3 skew(const Vec3& v);

}  // namespace flatflight
