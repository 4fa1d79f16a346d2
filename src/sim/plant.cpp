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
      w_max_(a.max_speed_radps) {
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

Plant::BodyVector Plant::body_derivative(const BodyVector& xb, const RotorSlots& w,
                                         const Vec3& wind) const {
  RigidBodyState s;
  s.p_ned_m = xb.segment<3>(0);
  s.v_ned_mps = xb.segment<3>(3);
  s.q_ib = Eigen::Quaterniond(xb(6), xb(7), xb(8), xb(9));
  s.omega_b_radps = xb.segment<3>(10);
  const Eigen::Vector4d wrench = W_ * w.cwiseAbs2();
  const Mat3 R_ib = s.q_ib.toRotationMatrix();
  const Vec3 drag = drag_force_ned(drag_, s.v_ned_mps, wind, R_ib);
  const RigidBodyDerivative d =
      rigid_body_derivative(body_, G_, s, R_ib, wrench(0), drag, wrench.tail<3>());
  BodyVector xd;
  xd << d.p_dot, d.v_dot, d.q_dot, d.omega_dot;
  return xd;
}

PlantVector Plant::derivative(const PlantVector& x, const RotorSlots& cmd, const Vec3& wind) const {
  const RotorSlots w = x.segment<kMaxRotors>(13);
  PlantVector xd;
  xd.head<13>() = body_derivative(x.head<13>(), w, wind);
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
  const BodyVector k1 = body_derivative(xb, w0, wind);
  const BodyVector k2 = body_derivative(xb + (h / 2) * k1, w_half, wind);
  const BodyVector k3 = body_derivative(xb + (h / 2) * k2, w_half, wind);
  const BodyVector k4 = body_derivative(xb + h * k3, w_full, wind);
  x.head<13>() += (h / 6) * (k1 + 2 * k2 + 2 * k3 + k4);
  x.segment<4>(6).normalize();
  x.segment<kMaxRotors>(13) = w_full;
}

}  // namespace flatflight::sim
