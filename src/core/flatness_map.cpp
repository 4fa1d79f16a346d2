#include "flatflight/core/flatness_map.h"

#include <cmath>

#include "flatflight/core/rotation.h"

namespace flatflight {

const char* to_string(MapStatus status) {
  switch (status) {
    case MapStatus::kOk:
      return "ok";
    case MapStatus::kFreeFall:
      return "free fall: the commanded thrust acceleration is zero, so the thrust direction "
             "(roll and pitch) is undefined";
    case MapStatus::kRollSingular:
      return "roll at +-90 deg: pitch is undefined";
  }
  return "unknown";
}

ControlState reference_state(const FlatOutput& y) {
  ControlState x;
  x << y.p_ned_m, y.v_ned_mps, y.psi_rad;
  return x;
}

ControlInput reference_input(const FlatOutput& y, double g) {
  ControlInput u;
  u << y.a_ned_mps2 - Vec3(0.0, 0.0, g), y.psi_rate_radps;
  return u;
}

Vec3 thrust_acceleration(double thrust_N, double roll, double pitch, double psi, double mass) {
  return rotation_ib({roll, pitch, psi}) * Vec3(0.0, 0.0, -thrust_N / mass);
}

namespace {
// The map's regularity tests (eqs. 18-22): |u_p|, then w = -Rz(psi)^T u_p / |u_p| and the
// cosine of the roll, hypot(w_x, w_z). Fills what it computed before the status is known.
struct TiltDirection {
  double norm = 0.0;
  Vec3 w = Vec3::Zero();
  double cos_roll = 0.0;
  MapStatus status = MapStatus::kOk;
};
TiltDirection tilt_direction(const Vec3& u_p, double psi) {
  TiltDirection d;
  d.norm = u_p.norm();
  if (!(d.norm >= kFreeFallAccel_mps2)) {
    d.status = MapStatus::kFreeFall;
    return d;
  }
  d.w = -(rotation_z(psi).transpose() * u_p) / d.norm;
  d.cos_roll = std::hypot(d.w.x(), d.w.z());
  if (d.cos_roll < kMinCosRoll) d.status = MapStatus::kRollSingular;
  return d;
}
}  // namespace

ThrustAttitude thrust_attitude_from_acceleration(const Vec3& u_p, double psi, double mass) {
  ThrustAttitude out;
  const TiltDirection d = tilt_direction(u_p, psi);
  out.thrust_N = mass * d.norm;
  out.status = d.status;
  if (d.status != MapStatus::kOk) return out;
  out.roll_rad = std::atan2(-d.w.y(), d.cos_roll);
  out.pitch_rad = std::atan2(d.w.x(), d.w.z());
  return out;
}

MapStatus thrust_attitude_status(const Vec3& u_p, double psi) {
  return tilt_direction(u_p, psi).status;
}

TiltRates tilt_rates(const Vec3& u_p, const Vec3& u_p_dot, double psi, double psi_rate) {
  const double norm = u_p.norm();
  const Vec3 n = -u_p / norm;
  const Vec3 n_dot = -(u_p_dot / norm - u_p * (u_p.dot(u_p_dot) / (norm * norm * norm)));
  const double c = std::cos(psi), s = std::sin(psi);
  Mat3 dRzT;  // d/dpsi of Rz(psi)^T
  dRzT << -s, c, 0.0, -c, -s, 0.0, 0.0, 0.0, 0.0;
  const Mat3 RzT = rotation_z(c, s).transpose();
  const Vec3 w = RzT * n;
  const Vec3 w_dot = psi_rate * (dRzT * n) + RzT * n_dot;
  const double xz2 = w.x() * w.x() + w.z() * w.z();
  TiltRates r;
  r.roll_rate_radps = -w_dot.y() / std::sqrt(xz2);
  r.pitch_rate_radps = (w.z() * w_dot.x() - w.x() * w_dot.z()) / xz2;
  return r;
}

double yaw_rate_command(double psi_rate, double roll, double pitch, double pitch_rate) {
  return psi_rate * std::cos(pitch) * std::cos(roll) - pitch_rate * std::sin(roll);
}

FeedForward feed_forward(const FlatOutput& y, double mass, double g) {
  FeedForward ff;
  const Vec3 u_p = y.a_ned_mps2 - Vec3(0.0, 0.0, g);
  const ThrustAttitude ta = thrust_attitude_from_acceleration(u_p, y.psi_rad, mass);
  ff.status = ta.status;
  ff.command.thrust_N = ta.thrust_N;
  if (ta.status != MapStatus::kOk) return ff;
  ff.command.roll_rad = ta.roll_rad;
  ff.command.pitch_rad = ta.pitch_rad;
  ff.tilt_rates = tilt_rates(u_p, y.j_ned_mps3, y.psi_rad, y.psi_rate_radps);
  ff.command.yaw_rate_radps =
      yaw_rate_command(y.psi_rate_radps, ta.roll_rad, ta.pitch_rad, ff.tilt_rates.pitch_rate_radps);
  ff.omega_b_radps = body_rates_from_euler_rates(
      {ta.roll_rad, ta.pitch_rad, y.psi_rad},
      Vec3(ff.tilt_rates.roll_rate_radps, ff.tilt_rates.pitch_rate_radps, y.psi_rate_radps));
  return ff;
}

}  // namespace flatflight
