#include "flatflight/sim/plant.h"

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

PlantVector Plant::derivative(const PlantVector& x, const RotorSlots& cmd, const Vec3& wind) const {
  RigidBodyState s;
  s.p_ned_m = x.segment<3>(0);
  s.v_ned_mps = x.segment<3>(3);
  s.q_ib = Eigen::Quaterniond(x(6), x(7), x(8), x(9));
  s.omega_b_radps = x.segment<3>(10);
  const RotorSlots w = x.segment<kMaxRotors>(13);
  const Eigen::Vector4d wrench = W_ * w.cwiseAbs2();
  const Mat3 R_ib = s.q_ib.toRotationMatrix();
  const Vec3 drag = drag_force_ned(drag_, s.v_ned_mps, wind, R_ib);
  const RigidBodyDerivative d =
      rigid_body_derivative(body_, G_, s, R_ib, wrench(0), drag, wrench.tail<3>());
  PlantVector xd;
  xd.segment<3>(0) = d.p_dot;
  xd.segment<3>(3) = d.v_dot;
  xd.segment<4>(6) = d.q_dot;
  xd.segment<3>(10) = d.omega_dot;
  xd.segment<kMaxRotors>(13) = (cmd - w) / tau_;
  return xd;
}

void Plant::step(PlantVector& x, const RotorSlots& speed_cmd, const Vec3& wind, double h) const {
  const RotorSlots cmd = speed_cmd.cwiseMax(w_min_).cwiseMin(w_max_).cwiseProduct(active_);
  const PlantVector k1 = derivative(x, cmd, wind);
  const PlantVector k2 = derivative(x + (h / 2) * k1, cmd, wind);
  const PlantVector k3 = derivative(x + (h / 2) * k2, cmd, wind);
  const PlantVector k4 = derivative(x + h * k3, cmd, wind);
  x += (h / 6) * (k1 + 2 * k2 + 2 * k3 + k4);
  x.segment<4>(6).normalize();
  x.segment(13, n_) = x.segment(13, n_).cwiseMax(w_min_).cwiseMin(w_max_);
}

}  // namespace flatflight::sim
