#include "flatflight/sim/motion_capture.h"

#include <cmath>

#include "flatflight/core/validation.h"

namespace flatflight::sim {

std::string MotionCaptureParams::validate() const {
  return first_error({check_nonnegative("position_sigma_m", position_sigma_m),
                      check_nonnegative("velocity_sigma_mps", velocity_sigma_mps),
                      check_nonnegative("attitude_sigma_rad", attitude_sigma_rad),
                      check_range("latency_s", latency_s, 0.0, 1.0, "must be in [0, 1] s")});
}

MotionCapture::MotionCapture(const MotionCaptureParams& p, double dt, std::uint64_t seed)
    : p_(p), rng_(seed) {
  delay_steps_ = p_.enabled ? static_cast<std::size_t>(std::lround(p_.latency_s / dt)) : 0;
  buffer_.resize(delay_steps_ + 1);
}

void MotionCapture::push(const Vec3& p, const Vec3& v, const Eigen::Vector4d& q_wxyz) {
  if (++head_ == buffer_.size()) head_ = 0;
  buffer_[head_] = Sample{p, v, q_wxyz};
  if (count_ < buffer_.size()) ++count_;
}

Measurement MotionCapture::read() {
  // Before the buffer has filled, the oldest stored sample stands in for the delayed one.
  const std::size_t back = std::min(delay_steps_, count_ == 0 ? 0 : count_ - 1);
  const Sample& s = buffer_[(head_ + buffer_.size() - back) % buffer_.size()];
  Measurement m;
  const Eigen::Quaterniond q(s.q_wxyz(0), s.q_wxyz(1), s.q_wxyz(2), s.q_wxyz(3));
  m.attitude = euler_from_rotation(q.toRotationMatrix());
  m.x << s.p, s.v, m.attitude.yaw_rad;
  if (!p_.enabled) return m;
  for (int i = 0; i < 3; ++i) m.x(i) += p_.position_sigma_m * normal_(rng_);
  for (int i = 3; i < 6; ++i) m.x(i) += p_.velocity_sigma_mps * normal_(rng_);
  m.attitude.roll_rad += p_.attitude_sigma_rad * normal_(rng_);
  m.attitude.pitch_rad += p_.attitude_sigma_rad * normal_(rng_);
  const double dpsi = p_.attitude_sigma_rad * normal_(rng_);
  m.attitude.yaw_rad = wrap_angle(m.attitude.yaw_rad + dpsi);
  m.x(6) = wrap_angle(m.x(6) + dpsi);
  return m;
}

}  // namespace flatflight::sim
