#include "flatflight/sim/attitude_controller.h"

#include <Eigen/Geometry>
#include <cmath>
#include <sstream>

namespace flatflight::sim {

std::string AttitudeControllerParams::validate() const {
  std::ostringstream s;
  auto positive = [&](const char* name, double v) {
    if (std::isfinite(v) && v > 0.0) return true;
    s << name << " = " << v << " is not allowed: must be > 0";
    return false;
  };
  if (!positive("rate_hz", rate_hz) || !positive("bandwidth_radps", bandwidth_radps) ||
      !positive("damping", damping) ||
      !positive("yaw_rate_bandwidth_radps", yaw_rate_bandwidth_radps))
    return s.str();
  if (bandwidth_radps * 4.0 > 2.0 * kPi * rate_hz) {
    s << "bandwidth_radps = " << bandwidth_radps << " is not allowed: must be below "
      << 2.0 * kPi * rate_hz / 4.0 << " (a quarter of the loop's sampling rate in rad/s)";
    return s.str();
  }
  return {};
}

AttitudeController::AttitudeController(const AttitudeControllerParams& p, double Jx, double Jy,
                                       double Jz)
    : J_(Jx, Jy, Jz),
      k_angle_(p.bandwidth_radps / (2.0 * p.damping)),
      k_rate_(2.0 * p.damping * p.bandwidth_radps),
      k_yaw_(p.yaw_rate_bandwidth_radps) {}

Vec3 AttitudeController::moments(const AttitudeCommand& cmd, const EulerAngles& e,
                                 const Vec3& w) const {
  const Vec3 rate_sp(k_angle_ * wrap_angle(cmd.roll_rad - e.roll_rad),
                     k_angle_ * wrap_angle(cmd.pitch_rad - e.pitch_rad), cmd.yaw_rate_radps);
  const Vec3 gains(k_rate_, k_rate_, k_yaw_);
  const Vec3 Jw = J_.cwiseProduct(w);
  return J_.cwiseProduct(gains.cwiseProduct(rate_sp - w)) + w.cross(Jw);
}

}  // namespace flatflight::sim
