#include "flatflight/core/disturbance_observer.h"

#include <Eigen/LU>
#include <cmath>

#include "flatflight/core/validation.h"

namespace flatflight {

std::string DisturbanceParams::validate() const {
  return first_error(
      {check_range("bandwidth_radps", bandwidth_radps, 0.1, 50.0,
                   "must be in [0.1, 50] rad/s (and at most half the control "
                   "rate in rad/s)"),
       check_range("max_accel_mps2", max_accel_mps2, 0.0, 50.0, "must be in [0, 50] m/s^2"),
       check_range("thrust_lag_s", thrust_lag_s, 0.0, 1.0, "must be in [0, 1] s"),
       check_range("lead_s", lead_s, 0.0, 1.0, "must be in [0, 1] s")});
}

DisturbanceObserver::DisturbanceObserver(const DisturbanceParams& p) : p_(p) { reset(); }

void DisturbanceObserver::reset() {
  est_ = {};
  v_hat_.setZero();
  thrust_N_ = 0.0;
  axis_ = Vec3::UnitZ();
  started_ = false;
}

namespace {
Vec3 norm_limited(const Vec3& x, double limit) {
  const double n = x.norm();
  return n > limit ? Vec3(x * (limit / n)) : x;
}
}  // namespace

void DisturbanceObserver::update(double dt, double thrust_cmd_N, const Mat3& R_ib, const Vec3& v,
                                 double mass_kg, double gravity_mps2, bool frozen,
                                 const Vec3& known) {
  // The thrust axis over the step: the mean of its two ends (the vehicle turns up to several
  // rad/s, and the axis at one end alone is a phantom disturbance of |a_T| w dt / 2).
  const Vec3 axis_then = axis_, axis_now = R_ib.col(2);
  axis_ = axis_now;
  if (!started_ || dt <= 0.0) {
    if (!started_) thrust_N_ = thrust_cmd_N;
    v_hat_ = v;
    started_ = true;
    return;
  }
  const double w = p_.bandwidth_radps;
  if (w * dt > 0.5) {
    // A gap in the measurements (the model's extrapolation over it is not to be trusted): start
    // v^ again.
    v_hat_ = v;
    thrust_N_ = thrust_cmd_N;
    return;
  }
  // The thrust over the step: the lag's exact response to the held command, at its mean.
  const double decay = p_.thrust_lag_s > 0.0 ? std::exp(-dt / p_.thrust_lag_s) : 0.0;
  const double mean_fraction = p_.thrust_lag_s > 0.0 ? p_.thrust_lag_s * (1.0 - decay) / dt : 1.0;
  const double thrust_mean_N = thrust_cmd_N + (thrust_N_ - thrust_cmd_N) * mean_fraction;
  thrust_N_ = thrust_cmd_N + (thrust_N_ - thrust_cmd_N) * decay;
  if (frozen) {
    v_hat_ = v;
    est_.rate_ned_mps3.setZero();
    est_.rate2_ned_mps4.setZero();
    return;
  }
  // Predict over the step with the model, then correct with the step's measurement (the
  // a-posteriori form: the newest velocity is used at once). Rows of X: v, d, d', d''.
  const Vec3 a_model = -(thrust_mean_N / mass_kg) * 0.5 * (axis_then + axis_now) +
                       gravity_mps2 * Vec3::UnitZ() + known;
  const Eigen::Matrix4d& F = transition(dt);
  Eigen::Matrix<double, 4, 3> X;
  X << v_hat_.transpose(), est_.accel_ned_mps2.transpose(), est_.rate_ned_mps3.transpose(),
      est_.rate2_ned_mps4.transpose();
  X = F * X;
  X.row(0) += dt * a_model.transpose();
  const Eigen::RowVector3d e = v.transpose() - X.row(0);
  X += gains_ * e;
  v_hat_ = X.row(0).transpose();
  est_.accel_ned_mps2 = norm_limited(X.row(1).transpose(), p_.max_accel_mps2);
  est_.rate_ned_mps3 = norm_limited(X.row(2).transpose(), p_.max_accel_mps2 * w);
  est_.rate2_ned_mps4 = norm_limited(X.row(3).transpose(), p_.max_accel_mps2 * w * w);
}

const Eigen::Matrix4d& DisturbanceObserver::transition(double dt) {
  if (dt == gains_dt_) return F_;
  // Per axis the state (v, d, d', d'') moves by F (a quadratic d, exactly over dt) and the
  // corrector measures H F, H = [1 0 0 0]: the error moves by (I - L H) F = F - L (H F).
  // Ackermann's formula places its four eigenvalues at z0 = exp(-w dt), the quadruple pole -w
  // sampled: L = phi(F) O^-1 e4, phi(z) = (z - z0)^4, O = [H F; H F^2; H F^3; H F^4].
  const double h2 = dt * dt / 2.0, h3 = dt * dt * dt / 6.0;
  F_ << 1.0, dt, h2, h3, 0.0, 1.0, dt, h2, 0.0, 0.0, 1.0, dt, 0.0, 0.0, 0.0, 1.0;
  const Eigen::RowVector4d C = Eigen::RowVector4d(1.0, 0.0, 0.0, 0.0) * F_;
  Eigen::Matrix4d O;
  O << C, C * F_, C * F_ * F_, C * F_ * F_ * F_;
  const double z0 = std::exp(-p_.bandwidth_radps * dt);
  const Eigen::Matrix4d M = F_ - z0 * Eigen::Matrix4d::Identity();
  gains_ = M * M * M * M * O.inverse() * Eigen::Vector4d::UnitW();
  gains_dt_ = dt;
  return F_;
}

Vec3 DisturbanceObserver::predicted(double ahead_s) const {
  return norm_limited(est_.accel_ned_mps2 + ahead_s * est_.rate_ned_mps3 +
                          0.5 * ahead_s * ahead_s * est_.rate2_ned_mps4,
                      p_.max_accel_mps2);
}

}  // namespace flatflight
