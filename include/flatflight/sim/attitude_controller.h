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
// Yaw: n = Jz k_r (r_d - r), k_r the yaw-rate bandwidth.

#include <string>

#include "flatflight/core/flatness_map.h"
#include "flatflight/core/rotation.h"
#include "flatflight/core/types.h"

namespace flatflight::sim {

/// Defaults: 15 rad/s tilt bandwidth and 6 rad/s yaw-rate bandwidth at 500 Hz, typical of
/// hobby-grade flight controllers of the MikroKopter class.
struct AttitudeControllerParams {
  double rate_hz = 500.0;                 ///< update rate [Hz]
  double bandwidth_radps = 15.0;          ///< roll/pitch closed-loop natural frequency [rad/s]
  double damping = 0.70710678118654752;   ///< roll/pitch damping ratio
  double yaw_rate_bandwidth_radps = 6.0;  ///< yaw-rate loop bandwidth [rad/s]
  std::string validate() const;
};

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
  /// Moments (l, m, n) [N m] from the command and the measured attitude and body rates.
  Vec3 moments(const AttitudeCommand& cmd, const EulerAngles& attitude,
               const Vec3& omega_b_radps) const;

 private:
  Vec3 J_;
  double k_angle_, k_rate_, k_yaw_;
};

}  // namespace flatflight::sim
