#pragma once
// The on-board attitude controller the paper relies on (its "Hexacopter" block): accepts
// nu = (T_d, phi_d, theta_d, r_d) and returns body moments for the mixer.
//
// Cascade per tilt axis: rate setpoint p_d = k_a (phi_d - phi), moment
// l = Jx k_w (p_d - p) (+ gyroscopic compensation omega x J omega). With motors of time
// constant tau between the moment command and the moment, the loop is
//   H(s) = k_w k_a / (tau s^3 + s^2 + k_w s + k_w k_a)
// (stable while k_a < 1/tau). The gains are k_w = 2 zeta w, k_a = w / (2 zeta), with w chosen
// so that |H(j bandwidth)| = 1/sqrt(2): the configured bandwidth is the -3 dB bandwidth of the
// whole inner loop, motors included (for tau = 0, w = bandwidth when zeta = 1/sqrt(2)).
// Yaw: n = Jz k_r (r_d - r), k_r the yaw-rate bandwidth. This Euler cascade is the `paper`
// firmware (type euler_cascade); it accepts only the attitude_yaw_rate command.
//
// type quaternion, as modern autopilots: the tilt-prioritised attitude law
// (core/tilt_prioritized_attitude.h) with gains k_a (tilt) and k_ya = k_r / (4 zeta^2) (yaw; the
// same ratio as the tilt's k_a to k_w) gives a body-rate setpoint, plus the command's body-rate
// feed-forward rotated into the current body frame; a rate loop with the motors inside turns
//   tau = J (k (omega_sp - omega) + omega_dot_ff) + omega x J omega,
//   J omega_dot_ff = tau_ff - omega_ff x J omega_ff    (from the command's torque feed-forward),
// k = (k_w, k_w, k_r). It accepts every command mode: attitude_yaw_rate (the attitude of roll,
// pitch and the measured yaw, r added to the yaw-rate setpoint), attitude_rates (attitude,
// rates and torque), rates (the body-rate setpoint goes straight to the rate loop). Between two
// commands an attitude_rates setpoint is propagated with its own feed-forward rate,
// q_d (x) exp(omega_ff age / 2), as a loop that accepts a rate feed-forward can: a held attitude
// would fight the rate it is given.
#include <Eigen/Geometry>
#include <optional>
#include <string>

#include "flatflight/core/command.h"
#include "flatflight/core/flatness_map.h"
#include "flatflight/core/rotation.h"
#include "flatflight/core/types.h"

namespace flatflight::sim {

/// Defaults: 15 rad/s tilt bandwidth and 6 rad/s yaw-rate bandwidth at 500 Hz, typical of
/// hobby-grade flight controllers of the MikroKopter class.
struct AttitudeControllerParams {
  enum class Type { kEulerCascade, kQuaternion };
  Type type = Type::kEulerCascade;
  double rate_hz = 500.0;                 ///< update rate [Hz]
  double bandwidth_radps = 15.0;          ///< roll/pitch closed-loop natural frequency [rad/s]
  double damping = 0.70710678118654752;   ///< roll/pitch damping ratio
  double yaw_rate_bandwidth_radps = 6.0;  ///< yaw-rate loop bandwidth [rad/s]
  std::string validate() const;
  /// Whether this attitude loop flies commands of the given mode.
  bool accepts(CommandMode mode) const;
};

/// "euler_cascade", "quaternion".
std::span<const EnumName<AttitudeControllerParams::Type>> enum_names(
    AttitudeControllerParams::Type);
const char* to_string(AttitudeControllerParams::Type t);
std::optional<AttitudeControllerParams::Type> parse_attitude_type(const std::string& s);

/// Gains of the tilt loop for the given motor time constant (see the header comment).
struct AttitudeGains {
  double k_angle = 0.0;  ///< k_a [1/s]
  double k_rate = 0.0;   ///< k_w [1/s]
  bool ok = false;       ///< false: the bandwidth cannot be reached with these motors
  /// Low-frequency lag of the tilt loop, 1/k_a [s]: what the position controller's
  /// feed-forward lead should make up for.
  double lag_s() const { return 1.0 / k_angle; }
};
AttitudeGains design_attitude_gains(const AttitudeControllerParams& p, double motor_tau_s);

class AttitudeController {
 public:
  /// J_*: the inertia the firmware assumes [kg m^2].
  /// Precondition: design_attitude_gains(p, motor_tau_s).ok.
  AttitudeController(const AttitudeControllerParams& p, double motor_tau_s, double Jx_kgm2,
                     double Jy_kgm2, double Jz_kgm2);
  /// Moments (l, m, n) [N m] from the command and the measured attitude (as a quaternion and
  /// as ZYX angles of the same rotation) and body rates. The Euler cascade flies any command
  /// by its (T, phi, theta, r) fields.
  /// command_age_s: time since the command arrived [s].
  Vec3 moments(const Command& cmd, const Eigen::Quaterniond& q_ib, const EulerAngles& attitude,
               const Vec3& omega_b_radps, double command_age_s = 0.0) const;
  /// The ZYX angles of R_ib that moments() reads (the cascade: roll and pitch; the quaternion
  /// loop: the yaw), the others NaN: the loop at its rate skips the inverse trigonometry it
  /// does not use (a NaN read by mistake would end the flight as diverged, not pass unseen).
  EulerAngles angles_read(const Mat3& R_ib) const;

 private:
  Vec3 quaternion_moments(const Command& cmd, const Eigen::Quaterniond& q_ib,
                          const EulerAngles& attitude, const Vec3& omega_b_radps,
                          double command_age_s) const;
  AttitudeControllerParams::Type type_;
  Vec3 J_;
  double k_angle_, k_rate_, k_yaw_, k_yaw_angle_;
};

}  // namespace flatflight::sim
