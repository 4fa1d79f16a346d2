#include "flatflight/sim/plant.h"

#include <cmath>

#include "flatflight/core/assert.h"

namespace flatflight::sim {

PlantVector pack(const PlantState& s) {
  PlantVector x = PlantVector::Zero();
  x.segment<3>(0) = s.body.p_ned_m;
  x.segment<3>(3) = s.body.v_ned_mps;
  x.segment<4>(6) << s.body.q_ib.w(), s.body.q_ib.x(), s.body.q_ib.y(), s.body.q_ib.z();
  x.segment<3>(10) = s.body.omega_b_radps;
  x.segment(13, s.rotor_speed_radps.size()) = s.rotor_speed_radps;
  return x;
}

PlantState unpack(const PlantVector& x, int n) {
  PlantState s;
  s.body.p_ned_m = x.segment<3>(0);
  s.body.v_ned_mps = x.segment<3>(3);
  s.body.q_ib = Eigen::Quaterniond(x(6), x(7), x(8), x(9));
  s.body.omega_b_radps = x.segment<3>(10);
  s.rotor_speed_radps = x.segment(13, n);
  return s;
}

Plant::Plant(const RigidBodyParams& body, const AirframeParams& a, const DragParams& drag)
    : body_(body),
      drag_(drag),
      G_(gamma_terms(body)),
      n_(static_cast<int>(a.rotors.size())),
      tau_(a.motor_tau_s),
      w_min_(a.min_speed_radps),
      w_max_(a.max_speed_radps),
      inv_mass_(1.0 / body.mass_kg),
      half_rho_cda_(0.5 * drag.air_density_kgpm3 * drag.body_cda_m2),
      rotor_drag_(drag.rotor_drag_b_Nspm) {
  FF_DEMAND(n_ >= 1 && n_ <= kMaxRotors);
  W_.setZero();
  active_.setZero();
  for (int i = 0; i < n_; ++i) {
    const auto& r = a.rotors[static_cast<size_t>(i)];
    const double kf = a.kf_N_per_radps2;
    W_.col(i) << kf, -r.position_b_m.y() * kf, r.position_b_m.x() * kf,
        -r.spin * a.km_Nm_per_radps2;
    active_(i) = 1.0;
  }
}

RotorSlots Plant::slots(const RotorVector& per_rotor) const {
  FF_DEMAND(per_rotor.size() == n_);
  RotorSlots s = RotorSlots::Zero();
  s.head(n_) = per_rotor;
  return s;
}

Plant::BodyVector Plant::body_derivative(const BodyVector& xb, const Eigen::Vector4d& wrench,
                                         const Vec3& wind) const {
  // rigid_body_derivative (rigid_body.h) with drag_force_ned (environment.h), fused: the
  // rotation, the drag and the translational chain sit on every RK4 stage's critical path, so
  // they are written out in scalars with the divisions done once in the constructor
  // (tests/sim/plant_test.cpp holds this equal to the two reference functions).
  const double qw = xb(6), qx = xb(7), qy = xb(8), qz = xb(9);
  // R_ib of the stage quaternion (unit to O(h^5); renormalised after each step).
  const double tx = 2.0 * qx, ty = 2.0 * qy, tz = 2.0 * qz;
  const double twx = tx * qw, twy = ty * qw, twz = tz * qw, txx = tx * qx, txy = ty * qx,
               txz = tz * qx, tyy = ty * qy, tyz = tz * qy, tzz = tz * qz;
  const double R00 = 1.0 - (tyy + tzz), R01 = txy - twz, R02 = txz + twy;
  const double R10 = txy + twz, R11 = 1.0 - (txx + tzz), R12 = tyz - twx;
  const double R20 = txz - twy, R21 = tyz + twx, R22 = 1.0 - (txx + tyy);
  double fx = 0.0, fy = 0.0, fz = 0.0;  // drag [N, NED]
  if (drag_.enabled) {
    const double ux = xb(3) - wind.x(), uy = xb(4) - wind.y(), uz = xb(5) - wind.z();
    // Rotor drag -R D R^T v_rel, then body drag -1/2 rho CdA |v_rel| v_rel.
    const double bx = -rotor_drag_(0) * (R00 * ux + R10 * uy + R20 * uz);
    const double by = -rotor_drag_(1) * (R01 * ux + R11 * uy + R21 * uz);
    const double bz = -rotor_drag_(2) * (R02 * ux + R12 * uy + R22 * uz);
    const double k = -half_rho_cda_ * std::sqrt(ux * ux + uy * uy + uz * uz);
    fx = (R00 * bx + R01 * by + R02 * bz) + k * ux;
    fy = (R10 * bx + R11 * by + R12 * bz) + k * uy;
    fz = (R20 * bx + R21 * by + R22 * bz) + k * uz;
  }
  const double T = wrench(0);
  BodyVector xd;
  xd.segment<3>(0) = xb.segment<3>(3);
  xd(3) = (fx - R02 * T) * inv_mass_;
  xd(4) = (fy - R12 * T) * inv_mass_;
  xd(5) = (fz - R22 * T) * inv_mass_ + body_.gravity_mps2;
  const Vec3 omega = xb.segment<3>(10);
  xd.segment<4>(6) = quaternion_derivative(Eigen::Quaterniond(qw, qx, qy, qz), omega);
  xd.segment<3>(10) = angular_acceleration(G_, body_.Jy_kgm2, omega, wrench.tail<3>());
  return xd;
}

PlantVector Plant::derivative(const PlantVector& x, const RotorSlots& cmd, const Vec3& wind) const {
  const RotorSlots w = x.segment<kMaxRotors>(13);
  PlantVector xd;
  xd.head<13>() = body_derivative(x.head<13>(), W_ * w.cwiseAbs2(), wind);
  xd.segment<kMaxRotors>(13) = (cmd - w) / tau_;
  return xd;
}

void Plant::step(PlantVector& x, const RotorSlots& speed_cmd, const Vec3& wind, double h) const {
  const RotorSlots cmd = speed_cmd.cwiseMax(w_min_).cwiseMin(w_max_).cwiseProduct(active_);
  // The motors are linear with a command held over the step: their exact solution
  // w(t) = c + d exp(-t / tau), d = w0 - c, feeds the rigid body's RK4 stages. The wrench is
  // linear in w^2, and RK4 weighs the stage inputs as Simpson's rule (1, 4, 1) / 6; the
  // middle stages get the speed whose square makes that rule exact for the mean of w^2:
  //   (1/h) int_0^h w^2 dt = c^2 + 2 c d a + d^2 b,  a = tau (1 - e) / h,
  //   b = tau (1 - e^2) / (2 h),  e = exp(-h / tau),
  //   w_mid^2 = (6 mean(w^2) - w0^2 - w1^2) / 4.
  // (Taking w(h/2) instead is Simpson's rule on w^2: over 10 s with 5 ms motors at 1 kHz it
  // drifts 35 times further from a fine-step reference, tests/sim/rigid_body_test.cpp.)
  if (h != cached_h_) {
    cached_h_ = h;
    decay_full_ = std::exp(-h / tau_);
    mean_lin_ = tau_ * (1.0 - decay_full_) / h;
    mean_sq_ = tau_ * (1.0 - decay_full_ * decay_full_) / (2.0 * h);
  }
  const RotorSlots w0 = x.segment<kMaxRotors>(13);
  const RotorSlots d = w0 - cmd;
  const RotorSlots w_full = cmd + d * decay_full_;
  const RotorSlots mean_w2 =
      cmd.cwiseAbs2() + 2.0 * mean_lin_ * cmd.cwiseProduct(d) + mean_sq_ * d.cwiseAbs2();
  const RotorSlots w_half =
      ((6.0 * mean_w2 - w0.cwiseAbs2() - w_full.cwiseAbs2()) * 0.25).cwiseMax(0.0).cwiseSqrt();
  const BodyVector xb = x.head<13>();
  const Eigen::Vector4d wrench_half = W_ * w_half.cwiseAbs2();
  const BodyVector k1 = body_derivative(xb, W_ * w0.cwiseAbs2(), wind);
  const BodyVector k2 = body_derivative(xb + (h / 2) * k1, wrench_half, wind);
  const BodyVector k3 = body_derivative(xb + (h / 2) * k2, wrench_half, wind);
  const BodyVector k4 = body_derivative(xb + h * k3, W_ * w_full.cwiseAbs2(), wind);
  x.head<13>() += (h / 6) * (k1 + 2 * k2 + 2 * k3 + k4);
  const double q_norm2 = x.segment<4>(6).squaredNorm();
  if (q_norm2 > 0.0) x.segment<4>(6) *= 1.0 / std::sqrt(q_norm2);  // one division, not four
  x.segment<kMaxRotors>(13) = w_full;
}

}  // namespace flatflight::sim
