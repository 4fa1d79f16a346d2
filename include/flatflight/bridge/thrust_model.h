#pragma once
// Newtons to the normalised throttle an autopilot takes, and back, and an online estimate of
// the hover throttle (battery sag, payload).
//
// Thrust curve (PX4's THR_MDL_FAC = f): the thrust fraction of a throttle u in [0, 1] is
//   k(u) = (1 - f) u + f u^2,   T(u) = T_max k(u),
// and T_max follows from the hover throttle u_h (PX4 MPC_THR_HOVER, ArduPilot MOT_THST_HOVER)
// and the weight: T_max = m g / k(u_h). The inverse, for f > 0:
//   u = (-(1 - f) + sqrt((1 - f)^2 + 4 f k)) / (2 f),   and u = k for f = 0.
//
// Hover-throttle estimator (the shape of PX4's mc_hover_thrust_estimator): one state, the
// hover thrust fraction h = k(u_h); the vertical acceleration measured upwards is
//   a_up = g (k_z / h - 1),   k_z = k(u) cos(tilt) (the vertical part of the thrust),
// linearised for a Kalman update with H = -g k_z / h^2; the state drifts as a random walk.

#include <cstdint>
#include <string>

namespace flatflight::bridge {

/// k(u) = (1 - f) u + f u^2: the thrust fraction of a throttle u for the curve factor f.
double thrust_fraction(double throttle, double curve_factor);

struct ThrustCurveParams {
  double hover_throttle = 0.5;  ///< u_h in (0, 1)
  double curve_factor = 0.0;    ///< f in [0, 1]: 0 linear, 1 quadratic
  std::string validate() const;
};

enum ThrustFlags : std::uint32_t {
  kThrottleOk = 0,
  kThrottleClamped = 1u << 0,  ///< the request was outside [0, 1] throttle
  kThrottleInvalid = 1u << 1,  ///< the request was NaN or infinite: the fallback was sent
};

struct Throttle {
  double throttle = 0.0;  ///< in [0, 1], always finite
  std::uint32_t flags = kThrottleOk;
};

class ThrustCurve {
 public:
  /// Throws ConfigError naming the field for invalid parameters or mass/gravity <= 0.
  ThrustCurve(const ThrustCurveParams& p, double mass_kg, double gravity_mps2);
  /// Throttle for a thrust [N]; a non-finite thrust gives the hover throttle and
  /// kThrottleInvalid (the caller decides whether to send it).
  Throttle throttle(double thrust_N) const;
  /// Thrust [N] of a throttle in [0, 1].
  double thrust_N(double throttle) const;
  double max_thrust_N() const { return max_thrust_N_; }
  /// A new hover throttle (from the estimator), same curve.
  void set_hover_throttle(double u_h);
  double hover_throttle() const { return params_.hover_throttle; }
  /// k(u), the thrust fraction of a throttle.
  double fraction(double throttle) const;
  /// The throttle of a thrust fraction k in [0, 1].
  double throttle_of_fraction(double k) const;

 private:
  ThrustCurveParams params_;
  double weight_N_;
  double max_thrust_N_;
};

struct HoverEstimatorParams {
  double initial_hover_fraction = 0.5;  ///< h at start
  double initial_std = 0.1;             ///< of h
  /// Random walk of h [1/sqrt(s)]: PX4's HTE_HT_NOISE. (0.01 made the racer's estimate swing
  /// 5% in a race-speed flight in wind, tripling the link's error.)
  double process_std_per_sqrt_s = 0.0036;
  /// Of the vertical acceleration measured as 50 ms velocity differences: motion-capture noise
  /// and the air's vertical gusts, which the hover throttle should not follow [m/s^2].
  double accel_noise_std_mps2 = 1.5;
  double innovation_gate_sigma = 3.0;  ///< larger innovations are not used
  std::string validate() const;
};

class HoverThrustEstimator {
 public:
  explicit HoverThrustEstimator(const HoverEstimatorParams& p, double gravity_mps2);
  /// One update: dt [s] since the last, the vertical thrust fraction sent (k(u) cos(tilt)),
  /// and the measured vertical acceleration, positive up [m/s^2]. Non-finite inputs, dt <= 0
  /// and gated innovations leave the estimate as it is and return false.
  bool update(double dt_s, double vertical_thrust_fraction, double accel_up_mps2);
  double hover_fraction() const { return h_; }
  double std_dev() const;

 private:
  HoverEstimatorParams p_;
  double g_;
  double h_, P_;
};

}  // namespace flatflight::bridge
