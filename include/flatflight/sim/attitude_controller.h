#pragma once
// The on-board attitude controller the paper relies on (its "Hexacopter" block): accepts
// nu = (T_d, phi_d, theta_d, r_d) and returns body moments for the mixer.
//
// Cascade per tilt axis: rate setpoint p_d = k_a (phi_d - phi), moment
// l = Jx k_w (p_d - p) (+ gyroscopic compensation omega x J omega), which closes
// phi'' + k_w phi' + k_w k_a phi = k_w k_a phi_d: a second-order loop with natural frequency
// w_n = bandwidth and damping zeta when k_w = 2 zeta w_n and k_a = w_n / (2 zeta). With
// zeta = 1/sqrt(2) the -3 dB bandwidth equals w_n. Yaw: n = Jz k_r (r_d - r), k_r the yaw-rate
// bandwidth.

#include <string>

#include "flatflight/core/flatness_map.h"
#include "flatflight/core/rotation.h"
#include "flatflight/core/types.h"

namespace flatflight::sim {

/// Defaults: 15 rad/s tilt bandwidth and 6 rad/s yaw-rate bandwidth at 500 Hz, typical of
/// hobby-grade flight controllers of the MikroKopter class.
struct AttitudeControllerParams {
  double rate_hz = 500.0;               ///< update rate [Hz]
  double bandwidth_radps = 15.0;        ///< roll/pitch closed-loop natural frequency [rad/s]
  double damping = 0.70710678118654752; ///< roll/pitch damping ratio
  double yaw_rate_bandwidth_radps = 6.0;  ///< yaw-rate loop bandwidth [rad/s]
  std::string validate() const;
};

class AttitudeController {
 public:
  /// J_*: the inertia the firmware assumes [kg m^2].
  AttitudeController(const AttitudeControllerParams& p, double Jx_kgm2, double Jy_kgm2,
                     double Jz_kgm2);
  /// Moments (l, m, n) [N m] from the command and the measured attitude and body rates.
  Vec3 moments(const AttitudeCommand& cmd, const EulerAngles& attitude,
               const Vec3& omega_b_radps) const;

 private:
  Vec3 J_;
  double k_angle_, k_rate_, k_yaw_;
};

}  // namespace flatflight::sim
