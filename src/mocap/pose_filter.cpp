#include "flatflight/mocap/pose_filter.h"

#include <cmath>
#include <string>

namespace flatflight::mocap {

std::string PoseFilterParams::validate(const std::string& prefix) const {
  const auto bad = [&](const char* key, double v, const char* rule) {
    return prefix + key + " = " + std::to_string(v) + " is not allowed: " + rule;
  };
  if (!(noise_m > 0.0 && noise_m <= 1.0)) return bad("noise_m", noise_m, "must be in (0, 1] m");
  if (!(jerk_noise > 0.0 && jerk_noise <= 1e5))
    return bad("jerk_noise", jerk_noise, "must be in (0, 1e5]");
  if (!(max_gap_s > 0.0 && max_gap_s <= 10.0))
    return bad("max_gap_s", max_gap_s, "must be in (0, 10] s");
  return {};
}

PoseFilter::PoseFilter(const PoseFilterParams& p) : p_(p) {}

const FilteredPose& PoseFilter::push(double time_s, const Vec3& p_m, const Eigen::Quaterniond& q) {
  const double dt = time_s - state_.time_s;
  const double r = p_.noise_m * p_.noise_m;
  if (!started_ || !(dt > 0.0) || dt > p_.max_gap_s) {
    if (started_) ++restarts_;
    started_ = true;
    state_ = FilteredPose{};
    state_.time_s = time_s;
    state_.p_m = p_m;
    state_.q = q;
    // Position known to the sample's noise; velocity unknown (a vehicle's few m/s).
    P_ = Eigen::Vector3d(r, 100.0, 1e4).asDiagonal();
    a_.setZero();
    return state_;
  }
  // Nearly constant acceleration: white jerk of density q (Bar-Shalom et al., 6.2.3).
  Eigen::Matrix3d F;
  F << 1.0, dt, 0.5 * dt * dt, 0.0, 1.0, dt, 0.0, 0.0, 1.0;
  const double qj = p_.jerk_noise * p_.jerk_noise;
  const double d2 = dt * dt, d3 = d2 * dt, d4 = d3 * dt, d5 = d4 * dt;
  Eigen::Matrix3d Q;
  Q << d5 / 20.0, d4 / 8.0, d3 / 6.0, d4 / 8.0, d3 / 3.0, d2 / 2.0, d3 / 6.0, d2 / 2.0, dt;
  Q *= qj;
  const Eigen::Matrix3d P = F * P_ * F.transpose() + Q;
  const double s = P(0, 0) + r;
  const Eigen::Vector3d K = P.col(0) / s;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d x_pred = F * Eigen::Vector3d(state_.p_m(i), state_.v_mps(i), a_(i));
    const double innovation = p_m(i) - x_pred(0);
    const Eigen::Vector3d x = x_pred + K * innovation;
    state_.p_m(i) = x(0);
    state_.v_mps(i) = x(1);
    a_(i) = x(2);
  }
  P_ = P - K * P.row(0);
  // Body rates: the rotation from the last attitude to this one, in the body's axes.
  Eigen::Quaterniond dq = state_.q.conjugate() * q;
  if (dq.w() < 0.0) dq.coeffs() = -dq.coeffs();
  const Eigen::AngleAxisd aa(dq);
  state_.omega_b_radps = aa.axis() * aa.angle() / dt;
  state_.q = q;
  state_.time_s = time_s;
  state_.velocity_valid = true;
  return state_;
}

}  // namespace flatflight::mocap
