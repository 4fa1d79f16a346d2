#pragma once
// The differentially flat block of the paper's Fig. 3 and the inverse maps f_p^-1, f_psi^-1.
//
//   reference state  x_r = (p, p', psi)                                  eq. (13), (25)
//   reference input  u_r = (p'' - (0, 0, g), psi')                       eqs. (27), (28)
//   forward map      u_p = R_ib(psi, theta, phi) (0, 0, -T) / m         eq. (15)
//   inverse map      T = m ||u_p||                                       eq. (18), corrected
//                    w = -Rz(psi)^T u_p / ||u_p|| = Ry(theta) Rx(phi) e3
//                      = (sin(theta) cos(phi), -sin(phi), cos(theta) cos(phi))
//                    phi = asin(-w2), theta = atan2(w1, w3)              eqs. (19)-(22), derived
//                                                                        from eq. (5):
//                                                                        docs/paper.md erratum 3
//   yaw rate         r = psi' cos(theta) cos(phi) - theta' sin(phi)      eq. (23)
//                    with theta' from the derivative of u_p (the jerk).
//
// Singular cases: ||u_p|| -> 0 (free fall: no thrust direction) and cos(phi) -> 0 (roll +-90 deg,
// where theta is undefined). They are reported by MapStatus, never as NaN.

#include <string>

#include "flatflight/core/command.h"
#include "flatflight/core/flat_output.h"
#include "flatflight/core/types.h"

namespace flatflight {

/// Below this thrust acceleration [m/s^2] the thrust direction is undefined (free fall).
constexpr double kFreeFallAccel_mps2 = 1e-3;
/// Below this |cos(roll)| the pitch angle is undefined (roll at +-90 deg).
constexpr double kMinCosRoll = 1e-6;

enum class MapStatus {
  kOk = 0,
  kFreeFall,      ///< ||u_p|| < kFreeFallAccel_mps2
  kRollSingular,  ///< |cos(phi)| < kMinCosRoll
};

/// Human-readable reason for a status.
const char* to_string(MapStatus status);

/// Eq. (13): x_r = (p, v, psi) with psi as given (unwrapped).
ControlState reference_state(const FlatOutput& y);

/// Eqs. (27)-(28): u_r = (a - g e3, psi').
ControlInput reference_input(const FlatOutput& y, double gravity_mps2);

/// Eq. (15): the inertial thrust acceleration [m/s^2] produced by thrust and attitude.
Vec3 thrust_acceleration(double thrust_N, double roll_rad, double pitch_rad, double psi_rad,
                         double mass_kg);

/// Result of the inverse map f_p^-1; on a singular status the angles are 0 and thrust is T.
struct ThrustAttitude {
  double thrust_N = 0.0;   ///< [N]
  double roll_rad = 0.0;   ///< phi [rad], in (-pi/2, pi/2)
  double pitch_rad = 0.0;  ///< theta [rad], in (-pi, pi]
  MapStatus status = MapStatus::kOk;
};

/// f_p^-1: thrust, roll and pitch from u_p [m/s^2, NED] at heading psi [rad], eqs. (18)-(22).
ThrustAttitude thrust_attitude_from_acceleration(const Vec3& u_p_mps2, double psi_rad,
                                                 double mass_kg);
/// The status thrust_attitude_from_acceleration(u_p, psi, m) gives, for any mass, without its
/// angles: the same tests on the same numbers (no atan2), for a caller that needs only whether
/// the map is regular.
MapStatus thrust_attitude_status(const Vec3& u_p_mps2, double psi_rad);

/// Roll and pitch rates [rad/s] of the inverse map, from u_p, its time derivative u_p'
/// [m/s^3] and the heading and heading rate. Precondition: status of the same inputs is kOk.
struct TiltRates {
  double roll_rate_radps = 0.0;
  double pitch_rate_radps = 0.0;
};
TiltRates tilt_rates(const Vec3& u_p_mps2, const Vec3& u_p_dot_mps3, double psi_rad,
                     double psi_rate_radps);

/// Eq. (23): the yaw-rate command r [rad/s] from the heading rate, roll, pitch and pitch rate.
double yaw_rate_command(double psi_rate_radps, double roll_rad, double pitch_rad,
                        double pitch_rate_radps);

/// Full feed-forward of a flat output: the commands, Euler angles and body rates that fly it.
struct FeedForward {
  Command command;                    ///< (T, phi, theta, r)
  TiltRates tilt_rates;               ///< phi', theta' [rad/s]
  Vec3 omega_b_radps = Vec3::Zero();  ///< body rates (p, q, r) [rad/s]
  MapStatus status = MapStatus::kOk;
};
FeedForward feed_forward(const FlatOutput& y, double mass_kg, double gravity_mps2);

}  // namespace flatflight
