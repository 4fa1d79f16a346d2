#pragma once
// Online estimate of the external acceleration: what the thrust and gravity do not explain.
//
// Model (NED, mass-normalised): v' = a_T + g e3 + d, with a_T = -(T / m) R_ib e3 the thrust
// acceleration the controller believes it applies (the commanded thrust through a first-order
// lag of thrust_lag_s, along the body -z axis of the measured attitude) and d the disturbance:
// drag of any form, wind, a mass or thrust-constant error (all of it, as an acceleration).
// d is modelled as a quadratic in time (d''' = 0), observed from the measured velocity by the
// fourth-order Luenberger observer on (v, d, d', d'') whose error has the quadruple pole -w
// (w = bandwidth_radps). Its estimate errs from a disturbance d by
//   (d - d^) / d = s^3 (s + 4 w) / (s + w)^4,  about 4 (W / w)^3 for a disturbance at W << w:
// the drag of a 10 m/s circle of 3.14 s (W = 2 rad/s) is followed within 0.5% at 25 rad/s
// (a ramp model, one order less, errs by 3 (W / w)^2: 2%, and 19% at 8 rad/s). White velocity
// noise reaches d^ the more, the higher w: w trades noise for lag (the tests measure both).
//
// Safe by construction: |d^| <= max_accel_mps2, |d^'| <= max_accel_mps2 w and
// |d^''| <= max_accel_mps2 w^2; while the caller reports saturation the estimate holds (its
// rates zeroed, v^ following v), so a thrust the vehicle could not deliver is never learnt as
// a disturbance; reset() (take-off, a new flight) starts from zero. Discretised at the control
// period dt as predictor and corrector: the model carries (v^, d^, d^', d^'') over the step
// exactly, the step's velocity corrects them with gains placed (Ackermann) so that the error's
// poles are exp(-w dt), the quadruple pole sampled; a step with w dt > 0.5 (a gap in the
// measurements) holds the estimate and starts v^ again.

#include <string>

#include "flatflight/core/types.h"

namespace flatflight {

/// The bandwidth a configuration derives from the vehicle's attitude loop, as its fraction:
/// the estimate acts through that loop, and above it the loop's lag makes the estimate ring
/// (the racer's 25 rad/s loop flew the aggressive suite best at 20 rad/s, 40 rad/s diverged).
constexpr double kDisturbanceBandwidthOfAttitudeLoop = 0.8;
/// And at most this over the delay its estimate acts through, w (L + tau) <= 0.5 rad, L the
/// latency the controller is told and tau the thrust lag: the phase that delay costs at w. The
/// racer's 12 m/s course in scenario fast (L = tau = 20 ms) flew 4 mm rms up to
/// w (L + tau) = 0.8 and diverged with 2 ms more latency than told, and over the MAVLink link
/// (6 ms more) above 0.6; at 0.5 both fly 4 mm (README, "A vehicle it does not know").
constexpr double kDisturbanceDelayPhase_rad = 0.5;

struct DisturbanceParams {
  bool enabled = false;           ///< off: the paper's controller, bit for bit
  double bandwidth_radps = 25.0;  ///< w, the observer's quadruple pole [rad/s]
  double max_accel_mps2 = 15.0;   ///< bound on |d^| [m/s^2]
  double thrust_lag_s = 0.02;     ///< the thrust's response to its command (the motors) [s]
  /// How far ahead the feed-forward extrapolates the estimate along its quadratic [s] (0: the
  /// estimate of now, which flew best in every measured case: the latency compensation
  /// already aligns the measurement with now).
  double lead_s = 0.0;
  std::string validate() const;
};

struct DisturbanceEstimate {
  Vec3 accel_ned_mps2 = Vec3::Zero();  ///< d^ [m/s^2]
  Vec3 rate_ned_mps3 = Vec3::Zero();   ///< d^' [m/s^3]
  Vec3 rate2_ned_mps4 = Vec3::Zero();  ///< d^'' [m/s^4]
};

class DisturbanceObserver {
 public:
  explicit DisturbanceObserver(const DisturbanceParams& p = {});
  /// Forgets everything; the next update starts v^ at the measured velocity.
  void reset();
  /// One step of dt [s] (0 on the first call: it only takes v^ = v). thrust_cmd_N is what was
  /// commanded over the step, R_ib the measured attitude at its end (the thrust axis is taken as
  /// the mean of the step's two ends), v the measured velocity at its end, mass and gravity the
  /// controller's belief. frozen: the step's command saturated.
  /// known_ned_mps2: an acceleration the caller already flies against (the drag it was told,
  /// at the measured state): the model includes it, so that d^ is only what is left, and the
  /// two are not counted twice.
  void update(double dt_s, double thrust_cmd_N, const Mat3& R_ib, const Vec3& v_ned_mps,
              double mass_kg, double gravity_mps2, bool frozen,
              const Vec3& known_ned_mps2 = Vec3::Zero());
  const DisturbanceEstimate& estimate() const { return est_; }
  /// d^ + ahead_s d^' + ahead_s^2 d^'' / 2, bounded as d^ is.
  Vec3 predicted(double ahead_s) const;
  const DisturbanceParams& params() const { return p_; }

 private:
  DisturbanceParams p_;
  DisturbanceEstimate est_;
  Vec3 v_hat_ = Vec3::Zero();
  double thrust_N_ = 0.0;      ///< the lagged thrust the observer believes is applied [N]
  Vec3 axis_ = Vec3::UnitZ();  ///< body z in NED at the previous step
  /// The corrector's gains (v, d, d') for the step dt, kept for the last dt.
  /// The model's transition over dt and (in gains_) the corrector's gains, kept for the last dt.
  const Eigen::Matrix4d& transition(double dt_s);
  Eigen::Matrix4d F_ = Eigen::Matrix4d::Identity();
  Eigen::Vector4d gains_ = Eigen::Vector4d::Zero();
  double gains_dt_ = -1.0;
  bool started_ = false;
};

}  // namespace flatflight
