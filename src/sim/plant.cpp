#include "flatflight/sim/plant.h"

#include <cmath>

#include "flatflight/core/assert.h"
#include "plant_kernel.h"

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

Plant::Plant(const RigidBodyParams& body, const AirframeParams& a, const DragParams& drag,
             AeroModel aero, const RotorAeroParams& rotor)
    : n_(static_cast<int>(a.rotors.size())),
      tau_(a.motor_tau_s),
      c_(std::make_unique<kernel::PlantCoefficients<double>>()) {
  FF_DEMAND(n_ >= 1 && n_ <= kMaxRotors);
  c_->inv_mass = 1.0 / body.mass_kg;
  c_->gravity = body.gravity_mps2;
  c_->inv_Jy = 1.0 / body.Jy_kgm2;
  const GammaTerms G = gamma_terms(body);
  for (int i = 0; i < 9; ++i) c_->g[i] = G.g[i];
  if (drag.enabled && aero == AeroModel::kLinear) {
    for (int i = 0; i < 3; ++i) c_->rotor_drag[i] = drag.rotor_drag_b_Nspm(i);
    c_->half_rho_cda = 0.5 * drag.air_density_kgpm3 * drag.body_cda_m2;
  }
  rotor_aero_ = drag.enabled && aero == AeroModel::kRotor;
  if (rotor_aero_) {
    c_->rotor_drag_w[0] = c_->rotor_drag_w[1] = rotor.rotor_drag_inplane;
    c_->rotor_drag_w[2] = rotor.rotor_drag_axial;
    c_->lift = rotor.translational_lift_Ns2pm2;
    for (int i = 0; i < 3; ++i) c_->parasitic[i] = rotor.parasitic_b_Ns2pm2(i);
  }
  for (int i = 0; i < n_; ++i) {
    const auto& r = a.rotors[static_cast<size_t>(i)];
    const double kf = a.kf_N_per_radps2;
    c_->W[0][i] = kf;
    c_->W[1][i] = -r.position_b_m.y() * kf;
    c_->W[2][i] = r.position_b_m.x() * kf;
    c_->W[3][i] = -r.spin * a.km_Nm_per_radps2;
    c_->active[i] = 1.0;
  }
  c_->w_min = a.min_speed_radps;
  c_->w_max = a.max_speed_radps;
  c_->h = -1.0;  // set by the first step
}

Plant::Plant(const Plant& o)
    : n_(o.n_),
      tau_(o.tau_),
      rotor_aero_(o.rotor_aero_),
      c_(std::make_unique<kernel::PlantCoefficients<double>>(*o.c_)) {}
Plant& Plant::operator=(const Plant& o) {
  if (this != &o) *this = Plant(o);
  return *this;
}
Plant::Plant(Plant&&) noexcept = default;
Plant& Plant::operator=(Plant&&) noexcept = default;
Plant::~Plant() = default;

RotorSlots Plant::slots(const RotorVector& per_rotor) const {
  FF_DEMAND(per_rotor.size() == n_);
  RotorSlots s = RotorSlots::Zero();
  s.head(n_) = per_rotor;
  return s;
}

PlantVector Plant::derivative(const PlantVector& x, const RotorSlots& cmd, const Vec3& wind) const {
  const RotorSlots w = x.segment<kMaxRotors>(13);
  double u[5];
  kernel::wrench<kMaxRotors>(*c_, w.data(), u);
  PlantVector xd;
  kernel::body_derivative(*c_, x.data(), u, wind.data(), xd.data());
  xd.segment<kMaxRotors>(13) = (cmd - w) / tau_;
  return xd;
}

const kernel::PlantCoefficients<double>& Plant::coefficients(double h) const {
  // The motors are linear with a command held over the step: their exact solution
  // w(t) = c + d exp(-t / tau), d = w0 - c, feeds the rigid body's RK4 stages. The wrench is
  // linear in w^2, and RK4 weighs the stage inputs as Simpson's rule (1, 4, 1) / 6; the
  // middle stages get the speed whose square makes that rule exact for the mean of w^2:
  //   (1/h) int_0^h w^2 dt = c^2 + 2 c d a + d^2 b,  a = tau (1 - e) / h,
  //   b = tau (1 - e^2) / (2 h),  e = exp(-h / tau),
  //   w_mid^2 = (6 mean(w^2) - w0^2 - w1^2) / 4.
  // (Taking w(h/2) instead is Simpson's rule on w^2: over 10 s with 5 ms motors at 1 kHz it
  // drifts 35 times further from a fine-step reference, tests/sim/rigid_body_test.cpp.)
  if (h != c_->h) {
    c_->h = h;
    c_->half_h = h / 2;
    c_->sixth_h = h / 6;
    c_->decay = std::exp(-h / tau_);
    c_->mean_lin = tau_ * (1.0 - c_->decay) / h;
    c_->mean_sq = tau_ * (1.0 - c_->decay * c_->decay) / (2.0 * h);
  }
  return *c_;
}

void Plant::step(PlantVector& x, const RotorSlots& speed_cmd, const Vec3& wind, double h) const {
  const kernel::PlantCoefficients<double>& c = coefficients(h);
  kernel::with_slot_count(n_, [&](auto slots) {
    if (rotor_aero_)
      kernel::step<slots(), true>(c, x.data(), speed_cmd.data(), wind.data());
    else
      kernel::step<slots(), false>(c, x.data(), speed_cmd.data(), wind.data());
  });
}

}  // namespace flatflight::sim
