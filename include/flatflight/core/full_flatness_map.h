#pragma once
// The full flatness map: from the flat output and its derivatives up to snap, the reference
// attitude as a quaternion, the body rates, the body angular accelerations, the torque that
// makes the rigid body follow them, and the collective thrust and its rate (Mellinger & Kumar
// 2011, written for NED/FRD and ZYX yaw; see docs/notation.md).
//
// With t = a - g e3 the mass-normalised thrust acceleration [m/s^2] and c = |t|:
//   z_b = -t / c (thrust along body -z),  y_c = (-sin psi, cos psi, 0),
//   x_b = y_c x z_b / |y_c x z_b|,  y_b = z_b x x_b,  R_ib = [x_b y_b z_b],
// which keeps x_b in the vertical plane of the heading, so that the ZYX yaw of R_ib is psi.
// Differentiating t = -c z_b with z_b' = q x_b - p y_b (body rates omega_b = (p, q, r)):
//   c' = -z_b.j,  p = y_b.j / c,  q = -x_b.j / c,
// and again with x_b' = r y_b - q z_b, y_b' = -r x_b + p z_b:
//   p' = (y_b.s - 2 c' p) / c + q r,  q' = -(x_b.s + 2 c' q) / c - p r.
// The yaw rate follows from keeping x_b.y_c = 0: with A = y_b.y_c, B = z_b.y_c, C = x_b.x_c,
//   r A = q B + psi' C,   r' A = q' B + q B' + psi'' C + psi' C' - r A',
//   A' = p B - psi' (y_b.x_c),  B' = -p A - psi' (z_b.x_c),  C' = r (y_b.x_c) - q (z_b.x_c).
// The torque is tau = J omega' + omega x J omega (the rigid body's Euler equation) and the
// thrust T = m c, T' = m c'.
//
// Singular cases, reported by MapStatus and never as NaN: free fall (c below
// kFreeFallAccel_mps2: no thrust direction) and a roll of +-90 deg (A, the cosine of the
// roll, below kMinCosRoll: the heading does not fix x_b). Then the attitude is the level
// attitude at heading psi and every rate is zero.

#include <Eigen/Geometry>

#include "flatflight/core/flat_output.h"
#include "flatflight/core/flatness_map.h"
#include "flatflight/core/trajectory.h"

namespace flatflight {

struct FullFeedForward {
  double thrust_N = 0.0;                                     ///< collective thrust T [N]
  double thrust_rate_Nps = 0.0;                              ///< T' [N/s]
  Eigen::Quaterniond q_ib = Eigen::Quaterniond::Identity();  ///< body (FRD) -> NED
  Mat3 R_ib = Mat3::Identity();                              ///< the same rotation as a matrix
  Vec3 omega_b_radps = Vec3::Zero();                         ///< body rates (p, q, r) [rad/s]
  Vec3 omega_dot_b_radps2 = Vec3::Zero();  ///< body angular acceleration [rad/s^2]
  Vec3 torque_b_Nm = Vec3::Zero();         ///< J omega' + omega x J omega [N m]
  MapStatus status = MapStatus::kOk;
};

/// The reference attitude alone (the first lines of the map above): R_ib from t = a - g e3 and
/// psi, with c = |t| and the heading's cosine and sine (which the rates reuse). Singular cases
/// as above: the level attitude at heading psi.
struct ReferenceAttitude {
  Mat3 R_ib = Mat3::Identity();    ///< body (FRD) -> NED
  double thrust_accel_mps2 = 0.0;  ///< c = |a - g e3| [m/s^2]
  double cos_psi = 1.0, sin_psi = 0.0;
  MapStatus status = MapStatus::kOk;
};
ReferenceAttitude reference_attitude(const FlatOutput& y, double gravity_mps2);

/// The rigid body's Euler equation: the torque tau = J omega' + omega x J omega [N m] that gives
/// the body rates omega_b [rad/s] the angular acceleration omega_dot_b [rad/s^2] (the map's last
/// step, also used on its rates by checks that keep them for several inertias).
Vec3 euler_torque(const Mat3& J_b_kgm2, const Vec3& omega_b_radps, const Vec3& omega_dot_b_radps2);

/// Precondition: mass_kg > 0, J_b_kgm2 symmetric (the body's inertia about its centre of
/// mass, FRD axes). Does not allocate.
FullFeedForward full_feed_forward(const FlatOutput& y, double mass_kg, double gravity_mps2,
                                  const Mat3& J_b_kgm2);

/// The same map over a box of flat outputs (trajectory.h), in interval arithmetic: bounds of
/// every quantity a check limits, holding the map's value at every point of the box. The same
/// equations as above, each vector product and quotient over intervals; the bounds overestimate
/// by about the box's width times the map's slope, so they tighten as the box shrinks.
struct FullFeedForwardBox {
  /// False when the box may hold a singular point (c below kFreeFallAccel_mps2, or |y_c x z_b|
  /// below kMinCosRoll, or A holding 0): then only c and the tilt are bounded and a caller
  /// subdivides.
  bool regular = false;
  Interval thrust_accel_mps2;  ///< c = |a - g e3| [m/s^2]
  Interval cos_tilt;           ///< (g - a_z) / c, the cosine of the tilt
  IVec3 omega_b_radps, omega_dot_b_radps2, torque_b_Nm;
};
FullFeedForwardBox full_feed_forward_box(const FlatOutputBox& y, double gravity_mps2,
                                         const Mat3& J_b_kgm2);

}  // namespace flatflight
