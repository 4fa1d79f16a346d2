#include "flatflight/core/tilt_prioritized_attitude.h"

#include <cmath>

namespace flatflight {

Vec3 tilt_prioritized_rate_setpoint(const Eigen::Quaterniond& q, const Eigen::Quaterniond& q_d,
                                    double k_tilt, double k_yaw) {
  const Eigen::Quaterniond e = q.conjugate() * q_d;
  const double w = e.w(), x = e.x(), y = e.y(), z = e.z();
  const double n2 = w * w + z * z;
  if (n2 < 1e-12) return Vec3(2.0 * k_tilt * x, 2.0 * k_tilt * y, 0.0);  // then x^2 + y^2 ~ 1
  const double n = std::sqrt(n2);
  const Vec3 tilt(2.0 * k_tilt * (w * x - y * z) / n, 2.0 * k_tilt * (w * y + x * z) / n, 0.0);
  return tilt + Vec3(0.0, 0.0, 2.0 * k_yaw * (w >= 0.0 ? 1.0 : -1.0) * z / n);
}

Vec3 desired_to_current_body(const Eigen::Quaterniond& q, const Eigen::Quaterniond& q_d,
                             const Vec3& v) {
  return (q.conjugate() * q_d) * v;
}

}  // namespace flatflight
