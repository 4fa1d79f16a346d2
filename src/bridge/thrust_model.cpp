#include "flatflight/bridge/thrust_model.h"

#include <algorithm>
#include <cmath>

#include "flatflight/core/errors.h"
#include "flatflight/core/validation.h"

namespace flatflight::bridge {

std::string ThrustCurveParams::validate() const {
  return first_error(
      {check_range("hover_throttle", hover_throttle, 1e-3, 0.999, "must be in (0, 1)"),
       check_range("curve_factor", curve_factor, 0.0, 1.0, "must be in [0, 1]")});
}

ThrustCurve::ThrustCurve(const ThrustCurveParams& p, double mass_kg, double g) : params_(p) {
  if (auto m = p.validate(); !m.empty()) throw ConfigError("link.thrust." + m);
  if (!(mass_kg > 0.0 && g > 0.0))
    throw ConfigError("link.thrust: the vehicle's mass and gravity must be > 0");
  weight_N_ = mass_kg * g;
  max_thrust_N_ = weight_N_ / fraction(p.hover_throttle);
}

double thrust_fraction(double u, double f) { return (1.0 - f) * u + f * u * u; }

double ThrustCurve::fraction(double u) const { return thrust_fraction(u, params_.curve_factor); }

double ThrustCurve::throttle_of_fraction(double k) const {
  const double f = params_.curve_factor;
  if (f < 1e-12) return k;
  return (-(1.0 - f) + std::sqrt((1.0 - f) * (1.0 - f) + 4.0 * f * k)) / (2.0 * f);
}

Throttle ThrustCurve::throttle(double thrust_N) const {
  Throttle t;
  if (!std::isfinite(thrust_N)) {
    t.throttle = params_.hover_throttle;
    t.flags = kThrottleInvalid;
    return t;
  }
  double k = thrust_N / max_thrust_N_;
  if (k < 0.0 || k > 1.0) {
    t.flags = kThrottleClamped;
    k = std::clamp(k, 0.0, 1.0);
  }
  t.throttle = std::clamp(throttle_of_fraction(k), 0.0, 1.0);
  return t;
}

double ThrustCurve::thrust_N(double u) const {
  return max_thrust_N_ * fraction(std::clamp(u, 0.0, 1.0));
}

void ThrustCurve::set_hover_throttle(double u_h) {
  params_.hover_throttle = std::clamp(u_h, 1e-3, 0.999);
  max_thrust_N_ = weight_N_ / fraction(params_.hover_throttle);
}

std::string HoverEstimatorParams::validate() const {
  return first_error({check_range("initial_hover_fraction", initial_hover_fraction, 0.02, 0.98,
                                  "must be in [0.02, 0.98]"),
                      check_positive("initial_std", initial_std),
                      check_nonnegative("process_std_per_sqrt_s", process_std_per_sqrt_s),
                      check_positive("accel_noise_std_mps2", accel_noise_std_mps2),
                      check_positive("innovation_gate_sigma", innovation_gate_sigma)});
}

HoverThrustEstimator::HoverThrustEstimator(const HoverEstimatorParams& p, double g)
    : p_(p), g_(g), h_(p.initial_hover_fraction), P_(p.initial_std * p.initial_std) {
  if (auto m = p.validate(); !m.empty()) throw ConfigError("link.hover_estimator." + m);
}

bool HoverThrustEstimator::update(double dt, double k_z, double a_up) {
  if (!(dt > 0.0 && std::isfinite(dt) && std::isfinite(k_z) && std::isfinite(a_up) && k_z > 0.0))
    return false;
  P_ += p_.process_std_per_sqrt_s * p_.process_std_per_sqrt_s * dt;
  const double predicted = g_ * (k_z / h_ - 1.0);
  const double H = -g_ * k_z / (h_ * h_);
  const double R = p_.accel_noise_std_mps2 * p_.accel_noise_std_mps2;
  const double S = H * P_ * H + R;
  const double innovation = a_up - predicted;
  if (innovation * innovation > p_.innovation_gate_sigma * p_.innovation_gate_sigma * S)
    return false;
  const double K = P_ * H / S;
  h_ = std::clamp(h_ + K * innovation, 0.02, 0.98);
  P_ = (1.0 - K * H) * P_;
  return true;
}

double HoverThrustEstimator::std_dev() const { return std::sqrt(P_); }

}  // namespace flatflight::bridge
