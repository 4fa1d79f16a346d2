#include "flatflight/sim/attitude_controller.h"

#include <Eigen/Geometry>
#include <cmath>
#include <complex>
#include <limits>
#include <sstream>

#include "flatflight/core/assert.h"
#include "flatflight/core/tilt_prioritized_attitude.h"
#include "flatflight/core/validation.h"

namespace flatflight::sim {

std::string AttitudeControllerParams::validate() const {
  if (auto m = first_error({check_range("rate_hz", rate_hz, 1.0, 1e5, "must be in [1, 1e5] Hz"),
                            check_positive("bandwidth_radps", bandwidth_radps),
                            check_positive("damping", damping),
                            check_positive("yaw_rate_bandwidth_radps", yaw_rate_bandwidth_radps)});
      !m.empty())
    return m;
  // A sampled loop needs a sampling rate of at least four times its bandwidth.
  const double limit = 2.0 * kPi * rate_hz / 4.0;
  if (bandwidth_radps > limit) {
    std::ostringstream s;
    s << "rate_hz = " << rate_hz << " with bandwidth_radps = " << bandwidth_radps
      << " is not allowed: the loop must sample at least 4 times its bandwidth, rate_hz >= "
      << 4.0 * bandwidth_radps / (2.0 * kPi) << " Hz (or bandwidth_radps <= " << limit << ")";
    return s.str();
  }
  return {};
}

bool AttitudeControllerParams::accepts(CommandMode mode) const {
  return type == Type::kQuaternion || mode == CommandMode::kAttitudeYawRate;
}

std::span<const EnumName<AttitudeControllerParams::Type>> enum_names(
    AttitudeControllerParams::Type) {
  using T = AttitudeControllerParams::Type;
  static constexpr EnumName<T> kNames[] = {{T::kEulerCascade, "euler_cascade"},
                                           {T::kQuaternion, "quaternion"}};
  return kNames;
}

const char* to_string(AttitudeControllerParams::Type t) { return enum_name(t); }

std::optional<AttitudeControllerParams::Type> parse_attitude_type(const std::string& s) {
  return parse_enum<AttitudeControllerParams::Type>(s);
}

AttitudeGains design_attitude_gains(const AttitudeControllerParams& p, double tau) {
  const double z = p.damping, B = p.bandwidth_radps;
  auto gains = [&](double w) {
    AttitudeGains g;
    g.k_angle = w / (2.0 * z);
    g.k_rate = 2.0 * z * w;
    return g;
  };
  auto gain_at_bandwidth = [&](double w) {
    const AttitudeGains g = gains(w);
    const std::complex<double> s(0.0, B);
    const double K = g.k_rate * g.k_angle;
    return std::abs(K / (tau * s * s * s + s * s + g.k_rate * s + K));
  };
  // |H(jB)| grows with w; search w in (0, w_max) with w_max at the stability limit k_a = 1/tau.
  double lo = 0.05 * B, hi = tau > 0.0 ? 0.999 * 2.0 * z / tau : 20.0 * B;
  const double target = 1.0 / std::sqrt(2.0);
  if (gain_at_bandwidth(lo) > target || gain_at_bandwidth(hi) < target) return AttitudeGains{};
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (gain_at_bandwidth(mid) < target ? lo : hi) = mid;
  }
  AttitudeGains g = gains(0.5 * (lo + hi));
  g.ok = true;
  return g;
}

AttitudeController::AttitudeController(const AttitudeControllerParams& p, double tau, double Jx,
                                       double Jy, double Jz)
    : type_(p.type), J_(Jx, Jy, Jz), k_yaw_(p.yaw_rate_bandwidth_radps) {
  const AttitudeGains g = design_attitude_gains(p, tau);
  FF_DEMAND(g.ok);
  k_angle_ = g.k_angle;
  k_rate_ = g.k_rate;
  k_yaw_angle_ = k_yaw_ / (4.0 * p.damping * p.damping);
}

Vec3 AttitudeController::quaternion_moments(const Command& cmd, const Eigen::Quaterniond& q,
                                            const EulerAngles& e, const Vec3& w,
                                            double age_s) const {
  Vec3 rate_sp = cmd.omega_b_radps;
  Vec3 J_alpha_ff = Vec3::Zero();
  if (cmd.mode == CommandMode::kAttitudeYawRate) {
    const Eigen::Quaterniond q_d(rotation_ib({cmd.roll_rad, cmd.pitch_rad, e.yaw_rad}));
    rate_sp = tilt_prioritized_rate_setpoint(q, q_d, k_angle_, k_yaw_angle_) +
              Vec3(0.0, 0.0, cmd.yaw_rate_radps);
  } else if (cmd.mode == CommandMode::kAttitudeRates) {
    const Vec3& w_ff = cmd.omega_b_radps;
    const double angle = w_ff.norm() * age_s;
    const Eigen::Quaterniond q_d =
        angle > 0.0 ? cmd.q_ib * Eigen::Quaterniond(Eigen::AngleAxisd(angle, w_ff.normalized()))
                    : cmd.q_ib;
    rate_sp = tilt_prioritized_rate_setpoint(q, q_d, k_angle_, k_yaw_angle_) +
              desired_to_current_body(q, q_d, w_ff);
    J_alpha_ff =
        desired_to_current_body(q, q_d, cmd.torque_b_Nm - w_ff.cross(J_.cwiseProduct(w_ff)));
  }
  const Vec3 gains(k_rate_, k_rate_, k_yaw_);
  return J_.cwiseProduct(gains.cwiseProduct(rate_sp - w)) + J_alpha_ff +
         w.cross(J_.cwiseProduct(w));
}

EulerAngles AttitudeController::angles_read(const Mat3& R) const {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  if (type_ == AttitudeControllerParams::Type::kQuaternion) return {nan, nan, yaw_from_rotation(R)};
  return {roll_from_rotation(R), pitch_from_rotation(R), nan};
}

Vec3 AttitudeController::moments(const Command& cmd, const Eigen::Quaterniond& q,
                                 const EulerAngles& e, const Vec3& w, double age_s) const {
  if (type_ == AttitudeControllerParams::Type::kQuaternion)
    return quaternion_moments(cmd, q, e, w, age_s);
  const Vec3 rate_sp(k_angle_ * wrap_angle(cmd.roll_rad - e.roll_rad),
                     k_angle_ * wrap_angle(cmd.pitch_rad - e.pitch_rad), cmd.yaw_rate_radps);
  const Vec3 gains(k_rate_, k_rate_, k_yaw_);
  const Vec3 Jw = J_.cwiseProduct(w);
  return J_.cwiseProduct(gains.cwiseProduct(rate_sp - w)) + w.cross(Jw);
}

}  // namespace flatflight::sim
