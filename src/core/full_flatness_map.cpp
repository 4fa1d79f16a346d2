#include "flatflight/core/full_flatness_map.h"

#include <algorithm>
#include <cmath>

#include "flatflight/core/rotation.h"

namespace flatflight {

ReferenceAttitude reference_attitude(const FlatOutput& y, double gravity_mps2) {
  ReferenceAttitude out;
  out.cos_psi = std::cos(y.psi_rad), out.sin_psi = std::sin(y.psi_rad);
  const Vec3 y_c(-out.sin_psi, out.cos_psi, 0.0);
  const Vec3 t = y.a_ned_mps2 - gravity_mps2 * Vec3::UnitZ();
  const double c = t.norm();
  out.thrust_accel_mps2 = c;
  auto level = [&](MapStatus status) {
    out.R_ib = rotation_z(out.cos_psi, out.sin_psi);
    out.status = status;
    return out;
  };
  if (c < kFreeFallAccel_mps2) return level(MapStatus::kFreeFall);
  const Vec3 z_b = -t / c;
  const Vec3 n = y_c.cross(z_b);
  if (n.norm() < kMinCosRoll) return level(MapStatus::kRollSingular);
  const Vec3 x_b = n / n.norm();
  out.R_ib.col(0) = x_b;
  out.R_ib.col(1) = z_b.cross(x_b);
  out.R_ib.col(2) = z_b;
  return out;
}

Vec3 euler_torque(const Mat3& J, const Vec3& omega, const Vec3& omega_dot) {
  return J * omega_dot + omega.cross(J * omega);
}

FullFeedForward full_feed_forward(const FlatOutput& y, double mass_kg, double gravity_mps2,
                                  const Mat3& J) {
  FullFeedForward out;
  const ReferenceAttitude att = reference_attitude(y, gravity_mps2);
  const double c = att.thrust_accel_mps2;
  out.R_ib = att.R_ib;
  out.thrust_N = mass_kg * c;
  out.status = att.status;
  if (att.status != MapStatus::kOk) {
    out.q_ib = Eigen::Quaterniond(out.R_ib);
    return out;
  }
  out.q_ib = Eigen::Quaterniond(out.R_ib).normalized();
  const Vec3 x_c(att.cos_psi, att.sin_psi, 0.0), y_c(-att.sin_psi, att.cos_psi, 0.0);
  const Vec3 x_b = out.R_ib.col(0), y_b = out.R_ib.col(1), z_b = out.R_ib.col(2);

  const Vec3& j = y.j_ned_mps3;
  const Vec3& s = y.s_ned_mps4;
  const double c_dot = -z_b.dot(j);
  const double p = y_b.dot(j) / c, q = -x_b.dot(j) / c;
  const double A = y_b.dot(y_c), B = z_b.dot(y_c), C = x_b.dot(x_c);
  const double psi_dot = y.psi_rate_radps, psi_ddot = y.psi_accel_radps2;
  const double r = (q * B + psi_dot * C) / A;
  const double p_dot = (y_b.dot(s) - 2.0 * c_dot * p) / c + q * r;
  const double q_dot = -(x_b.dot(s) + 2.0 * c_dot * q) / c - p * r;
  const double ybxc = y_b.dot(x_c), zbxc = z_b.dot(x_c);
  const double A_dot = p * B - psi_dot * ybxc;
  const double B_dot = -p * A - psi_dot * zbxc;
  const double C_dot = r * ybxc - q * zbxc;
  const double r_dot = (q_dot * B + q * B_dot + psi_ddot * C + psi_dot * C_dot - r * A_dot) / A;

  out.omega_b_radps = Vec3(p, q, r);
  out.omega_dot_b_radps2 = Vec3(p_dot, q_dot, r_dot);
  out.torque_b_Nm = euler_torque(J, out.omega_b_radps, out.omega_dot_b_radps2);
  out.thrust_rate_Nps = mass_kg * c_dot;
  return out;
}

FullFeedForwardBox full_feed_forward_box(const FlatOutputBox& y, double g, const Mat3& J) {
  FullFeedForwardBox out;
  const IVec3& a = y.a_ned_mps2;
  const IVec3 t = {a[0], a[1], a[2] - Interval(g)};
  const Interval c = norm(t);
  out.thrust_accel_mps2 = c;
  const Interval up_accel = Interval(g) - a[2];
  out.cos_tilt = up_accel / c;
  // The same without the dependency of c on a_z (which leaves a vertical path tens of degrees of
  // tilt until its boxes are tiny): the tilt grows with |a_h| and falls with g - a_z, so while
  // g - a_z > 0 its cosine is least at the largest |a_h| and the smallest g - a_z.
  // The horizontal part's bound from the trajectory's own, where it has one (its axes' peaks
  // apart: a turn).
  const double up = up_accel.lo,
               side = std::sqrt(std::min((sq(a[0]) + sq(a[1])).hi, y.horizontal_accel_sq_m2ps4.hi));
  if (up > 0.0) out.cos_tilt.lo = std::max(out.cos_tilt.lo, up / std::hypot(up, side));
  if (!(c.lo >= kFreeFallAccel_mps2) || !c.bounded()) return out;
  const IVec3 z_b = Interval(-1.0) * t / c;
  const IVec3 y_c = {-y.sin_psi, y.cos_psi, Interval(0.0)};
  const IVec3 x_c = {y.cos_psi, y.sin_psi, Interval(0.0)};
  const IVec3 n = cross(y_c, z_b);
  const Interval n_norm = norm(n);
  if (!(n_norm.lo >= kMinCosRoll)) return out;
  const IVec3 x_b = n / n_norm;
  const IVec3 y_b = cross(z_b, x_b);

  const IVec3& j = y.j_ned_mps3;
  const IVec3& s = y.s_ned_mps4;
  const Interval c_dot = -dot(z_b, j);
  const Interval p = dot(y_b, j) / c, q = -dot(x_b, j) / c;
  const Interval A = dot(y_b, y_c), B = dot(z_b, y_c), C = dot(x_b, x_c);
  if (A.contains(0.0)) return out;
  const Interval& psi_dot = y.psi_rate_radps;
  const Interval& psi_ddot = y.psi_accel_radps2;
  const Interval r = (q * B + psi_dot * C) / A;
  const Interval two(2.0);
  const Interval p_dot = (dot(y_b, s) - two * c_dot * p) / c + q * r;
  const Interval q_dot = -(dot(x_b, s) + two * c_dot * q) / c - p * r;
  const Interval ybxc = dot(y_b, x_c), zbxc = dot(z_b, x_c);
  const Interval A_dot = p * B - psi_dot * ybxc;
  const Interval B_dot = -p * A - psi_dot * zbxc;
  const Interval C_dot = r * ybxc - q * zbxc;
  const Interval r_dot = (q_dot * B + q * B_dot + psi_ddot * C + psi_dot * C_dot - r * A_dot) / A;

  out.omega_b_radps = {p, q, r};
  out.omega_dot_b_radps2 = {p_dot, q_dot, r_dot};
  const auto times_J = [&](const IVec3& w) {
    IVec3 out_w;
    for (int i = 0; i < 3; ++i)
      out_w[static_cast<std::size_t>(i)] =
          Interval(J(i, 0)) * w[0] + Interval(J(i, 1)) * w[1] + Interval(J(i, 2)) * w[2];
    return out_w;
  };
  out.torque_b_Nm =
      times_J(out.omega_dot_b_radps2) + cross(out.omega_b_radps, times_J(out.omega_b_radps));
  out.regular = true;
  return out;
}

}  // namespace flatflight
