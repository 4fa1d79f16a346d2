#include "flatflight/core/rotation.h"

#include <algorithm>
#include <cmath>

namespace flatflight {

double tilt_rad(double roll_rad, double pitch_rad) {
  return std::acos(std::clamp(std::cos(roll_rad) * std::cos(pitch_rad), -1.0, 1.0));
}

Mat3 rotation_z(double psi_rad) { return rotation_z(std::cos(psi_rad), std::sin(psi_rad)); }

Mat3 rotation_z(double c, double s) {
  Mat3 R;
  R << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  return R;
}

Mat3 rotation_ib(const EulerAngles& e) {
  const double cf = std::cos(e.roll_rad), sf = std::sin(e.roll_rad);
  const double ct = std::cos(e.pitch_rad), st = std::sin(e.pitch_rad);
  const double cp = std::cos(e.yaw_rad), sp = std::sin(e.yaw_rad);
  Mat3 R;
  R << ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp,  //
      ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp,   //
      -st, sf * ct, cf * ct;
  return R;
}

double roll_from_rotation(const Mat3& R) { return std::atan2(R(2, 1), R(2, 2)); }
double pitch_from_rotation(const Mat3& R) { return -std::asin(std::clamp(R(2, 0), -1.0, 1.0)); }
double yaw_from_rotation(const Mat3& R) { return std::atan2(R(1, 0), R(0, 0)); }

EulerAngles euler_from_rotation(const Mat3& R) {
  EulerAngles e;
  e.pitch_rad = pitch_from_rotation(R);
  e.roll_rad = roll_from_rotation(R);
  e.yaw_rad = yaw_from_rotation(R);
  return e;
}

Vec3 euler_rates_from_body_rates(const EulerAngles& e, const Vec3& w) {
  const double cf = std::cos(e.roll_rad), sf = std::sin(e.roll_rad);
  const double ct = std::cos(e.pitch_rad), tt = std::tan(e.pitch_rad);
  return {w.x() + sf * tt * w.y() + cf * tt * w.z(), cf * w.y() - sf * w.z(),
          (sf * w.y() + cf * w.z()) / ct};
}

Vec3 body_rates_from_euler_rates(const EulerAngles& e, const Vec3& d) {
  const double cf = std::cos(e.roll_rad), sf = std::sin(e.roll_rad);
  const double ct = std::cos(e.pitch_rad), st = std::sin(e.pitch_rad);
  return {d.x() - st * d.z(), cf * d.y() + sf * ct * d.z(), -sf * d.y() + cf * ct * d.z()};
}

double wrap_angle(double a) {
  // Already in (-pi, pi]: remainder would return it unchanged (|a / 2 pi| <= 1/2 rounds to 0),
  // so skip it (a control loop wraps angles that are inside at nearly every step).
  if (a > -kPi && a <= kPi) return a;
  double w = std::remainder(a, 2.0 * kPi);  // in [-pi, pi]
  if (w <= -kPi) w += 2.0 * kPi;
  return w;
}

Mat3 skew(const Vec3& v) {
  Mat3 S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

}  // namespace flatflight
