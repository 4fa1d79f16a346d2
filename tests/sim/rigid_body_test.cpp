#include "flatflight/sim/rigid_body.h"

#include <random>

#include "flatflight/core/rotation.h"
#include "flatflight/sim/mixer.h"
#include "flatflight/sim/plant.h"
#include "flatflight/sim/simulator.h"
#include "support/matchers.h"

namespace flatflight::sim {
namespace {
using flatflight::testing::AllNear;

TEST(RigidBody, GammaTermsEqualTheInertiaFormWithJxz) {
  RigidBodyParams p;
  p.Jxz_kgm2 = 0.004;
  Mat3 J;
  J << p.Jx_kgm2, 0, -p.Jxz_kgm2, 0, p.Jy_kgm2, 0, -p.Jxz_kgm2, 0, p.Jz_kgm2;
  const GammaTerms G = gamma_terms(p);
  std::mt19937_64 rng(1);
  std::normal_distribution<double> nd(0.0, 2.0);
  for (int i = 0; i < 100; ++i) {
    const Vec3 w(nd(rng), nd(rng), nd(rng)), M(nd(rng), nd(rng), nd(rng));
    const Vec3 expected = J.inverse() * (M - w.cross(J * w));
    EXPECT_TRUE(AllNear(angular_acceleration(G, p.Jy_kgm2, w, M), expected, 1e-10));
  }
}

TEST(RigidBody, HoverIsAnEquilibrium) {
  const VehicleModel v = default_hexacopter();
  const Plant plant(v.body, v.airframe, DragParams{});
  const Mixer mixer(v.airframe, v.airframe.kf_N_per_radps2);
  PlantState s;
  s.body.p_ned_m = Vec3(0.3, -0.2, -1.0);
  s.rotor_speed_radps =
      mixer.mix(v.body.mass_kg * v.body.gravity_mps2, Vec3::Zero()).speed_cmd_radps;
  PlantVector x = pack(s);
  const RotorSlots cmd = plant.slots(s.rotor_speed_radps);
  for (int k = 0; k < 10000; ++k) plant.step(x, cmd, Vec3::Zero(), 1e-3);
  EXPECT_LE((x.segment<3>(0) - s.body.p_ned_m).norm(), 1e-9);
  EXPECT_LE(x.segment<3>(10).norm(), 1e-9);
}

TEST(RigidBody, FreeFallMatchesHalfGTSquared) {
  VehicleModel v = default_hexacopter();
  v.airframe.min_speed_radps = 0.0;
  const Plant plant(v.body, v.airframe, DragParams{});
  PlantState s;
  s.rotor_speed_radps = RotorVector::Zero(6);
  s.body.v_ned_mps = Vec3(0.5, 0.0, 0.0);
  PlantVector x = pack(s);
  const double dt = 1e-3;
  for (int k = 0; k < 3000; ++k) plant.step(x, RotorSlots::Zero(), Vec3::Zero(), dt);
  const double t = 3.0, g = v.body.gravity_mps2;
  EXPECT_NEAR(x(2), 0.5 * g * t * t, 1e-9);
  EXPECT_NEAR(x(0), 0.5 * t, 1e-12);
  EXPECT_NEAR(x(5), g * t, 1e-9);
}

TEST(RigidBody, EulerKinematicsAgreeWithQuaternionIntegration) {
  // Integrate eq. (11) for the Euler angles and q' = q (x) (0, w)/2 side by side.
  auto omega = [](double t) {
    return Vec3(0.8 * std::sin(1.3 * t), 0.6 * std::cos(0.7 * t), 0.9 + 0.3 * std::sin(2.1 * t));
  };
  EulerAngles e{0.1, -0.2, 0.3};
  Eigen::Quaterniond q(rotation_ib(e));
  Vec3 ev(e.roll_rad, e.pitch_rad, e.yaw_rad);
  const double dt = 1e-3;
  auto ed = [&](double t, const Vec3& a) {
    return euler_rates_from_body_rates({a.x(), a.y(), a.z()}, omega(t));
  };
  auto qd = [&](double t, const Eigen::Vector4d& a) {
    return quaternion_derivative(Eigen::Quaterniond(a(0), a(1), a(2), a(3)), omega(t));
  };
  Eigen::Vector4d qv(q.w(), q.x(), q.y(), q.z());
  for (int k = 0; k < 5000; ++k) {
    const double t = k * dt;
    const Vec3 a1 = ed(t, ev), a2 = ed(t + dt / 2, ev + dt / 2 * a1),
               a3 = ed(t + dt / 2, ev + dt / 2 * a2), a4 = ed(t + dt, ev + dt * a3);
    ev += dt / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
    const Eigen::Vector4d b1 = qd(t, qv), b2 = qd(t + dt / 2, qv + dt / 2 * b1),
                          b3 = qd(t + dt / 2, qv + dt / 2 * b2), b4 = qd(t + dt, qv + dt * b3);
    qv += dt / 6 * (b1 + 2 * b2 + 2 * b3 + b4);
    qv.normalize();
  }
  const Mat3 R_euler = rotation_ib({ev.x(), ev.y(), ev.z()});
  const Mat3 R_quat = Eigen::Quaterniond(qv(0), qv(1), qv(2), qv(3)).toRotationMatrix();
  EXPECT_TRUE(AllNear(R_euler, R_quat, 1e-9));
}

}  // namespace
}  // namespace flatflight::sim

namespace flatflight::sim {
namespace {

TEST(Plant, RungeKuttaWithTheMotorsMatchesAFineStepReference) {
  // 5 ms motors driven by a command that changes every 2 ms (a 500 Hz attitude loop), 10 s.
  // One 1 ms step per physics step against 100 steps of 10 us with the same held commands:
  // with the middle-stage rotor speeds that make RK4's Simpson weights exact for the mean of
  // w^2 the drift measured 7.2e-9 m; taking w(h/2) there (Simpson's rule on w^2) gave 2.5e-7 m.
  VehicleModel v = default_hexacopter();
  v.airframe.motor_tau_s = 0.005;
  const Plant plant(v.body, v.airframe, DragParams{});
  PlantState s;
  s.body.p_ned_m = Vec3(0, 0, -1);
  s.rotor_speed_radps = RotorVector::Constant(6, 532.0);
  PlantVector coarse = pack(s), fine = coarse;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  RotorSlots cmd = plant.slots(s.rotor_speed_radps);
  for (int k = 0; k < 10000; ++k) {
    if (k % 2 == 0) {
      // Hover speed with a slowly varying, small differential: the body tilts and turns.
      for (int i = 0; i < 6; ++i)
        cmd(i) = 532.0 + 4.0 * std::sin(0.3 * k * 1e-3 + i) + 2.0 * u(rng);
    }
    plant.step(coarse, cmd, Vec3::Zero(), 1e-3);
    for (int j = 0; j < 100; ++j) plant.step(fine, cmd, Vec3::Zero(), 1e-5);
  }
  const double drift_m = (coarse.head<3>() - fine.head<3>()).norm();
  EXPECT_LE(drift_m, 1e-8) << drift_m;
  // The flight was not trivial: the vehicle moved and turned.
  EXPECT_GT((fine.head<3>() - s.body.p_ned_m).norm(), 0.1);
}

class PlantDerivative : public ::testing::TestWithParam<AeroModel> {};

TEST_P(PlantDerivative, ItsFusedDerivativeIsTheRigidBodyWithRotorsAndDrag) {
  // Plant::derivative writes rigid_body_derivative and drag_force_ned (or rotor_aero_force_ned)
  // out in scalars; here both are evaluated on random states (tilted, turning, in wind, with
  // drag) and must agree.
  VehicleModel v = default_hexacopter();
  v.body.Jxz_kgm2 = 0.002;
  DragParams drag;
  drag.enabled = true;
  drag.rotor_drag_b_Nspm = Vec3(0.3, 0.2, 0.1);
  RotorAeroParams rotor;
  rotor.parasitic_b_Ns2pm2 = Vec3(0.01, 0.02, 0.03);
  const AeroModel aero = GetParam();
  const Plant plant(v.body, v.airframe, drag, aero, rotor);
  const GammaTerms G = gamma_terms(v.body);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    PlantState s;
    s.body.p_ned_m = Vec3(u(rng), u(rng), u(rng));
    s.body.v_ned_mps = 8.0 * Vec3(u(rng), u(rng), u(rng));
    s.body.q_ib = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
    s.body.omega_b_radps = 3.0 * Vec3(u(rng), u(rng), u(rng));
    s.rotor_speed_radps = RotorVector(6);
    for (int i = 0; i < 6; ++i) s.rotor_speed_radps(i) = 500.0 + 100.0 * u(rng);
    const Vec3 wind = 4.0 * Vec3(u(rng), u(rng), u(rng));
    const PlantVector xd = plant.derivative(pack(s), plant.slots(s.rotor_speed_radps), wind);
    const Mat3 R = s.body.q_ib.toRotationMatrix();
    const Eigen::Vector4d w = rotor_wrench(v.airframe, s.rotor_speed_radps);
    const RigidBodyDerivative d = rigid_body_derivative(
        v.body, G, s.body, R, w(0),
        aero == AeroModel::kLinear
            ? drag_force_ned(drag, s.body.v_ned_mps, wind, R)
            : rotor_aero_force_ned(rotor, s.body.v_ned_mps, wind, R, s.rotor_speed_radps.sum()),
        w.tail<3>());
    EXPECT_TRUE(AllNear(xd.segment<3>(0), d.p_dot, 1e-13));
    EXPECT_TRUE(AllNear(xd.segment<3>(3), d.v_dot, 1e-12)) << xd.segment<3>(3).transpose();
    EXPECT_TRUE(AllNear(xd.segment<4>(6), d.q_dot, 1e-13));
    EXPECT_TRUE(AllNear(xd.segment<3>(10), d.omega_dot, 1e-9));
    // Motors relax toward the command they hold (here equal: no change).
    EXPECT_LE(xd.segment<6>(13).cwiseAbs().maxCoeff(), 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(BothAerodynamics, PlantDerivative,
                         ::testing::Values(AeroModel::kLinear, AeroModel::kRotor));

}  // namespace
}  // namespace flatflight::sim

#include "flatflight/core/full_flatness_map.h"
#include "flatflight/core/trajectories.h"

namespace flatflight::sim {
namespace {

TEST(RigidBody, TheFullFeedForwardFliesTheReferenceOpenLoop) {
  // The thrust and torque of full_feed_forward, applied open loop to the rigid body (RK4 at
  // 1 kHz, no controller, no disturbance) from the reference state, follow the aggressive
  // figure eight's reference attitude for a whole lap: the torque is exactly what the body
  // needs (Euler's equation with Jxz), the thrust what the translation needs.
  RigidBodyParams p;
  p.mass_kg = 0.8;
  p.Jx_kgm2 = 0.004;
  p.Jy_kgm2 = 0.005;
  p.Jz_kgm2 = 0.008;
  p.Jxz_kgm2 = 0.0005;
  const GammaTerms G = gamma_terms(p);
  Mat3 J;
  J << p.Jx_kgm2, 0, -p.Jxz_kgm2, 0, p.Jy_kgm2, 0, -p.Jxz_kgm2, 0, p.Jz_kgm2;
  FigureEightParams f;
  f.alpha_m = 5.0;
  f.beta_m = 5.0;
  f.gamma_m = 0.0;
  f.lap_s = 6.2832;
  f.heading.mode = HeadingProfile::Mode::kRotating;
  const FigureEight eight(f);
  auto ff = [&](double t) {
    return full_feed_forward(eight.sample(t), p.mass_kg, p.gravity_mps2, J);
  };
  RigidBodyState s;
  const FullFeedForward f0 = ff(0.0);
  s.p_ned_m = eight.sample(0.0).p_ned_m;
  s.v_ned_mps = eight.sample(0.0).v_ned_mps;
  s.q_ib = f0.q_ib;
  s.omega_b_radps = f0.omega_b_radps;
  auto deriv = [&](const RigidBodyState& x, double t) {
    const FullFeedForward u = ff(t);
    return rigid_body_derivative(p, G, x, x.q_ib.toRotationMatrix(), u.thrust_N, Vec3::Zero(),
                                 u.torque_b_Nm);
  };
  auto add = [](RigidBodyState x, const RigidBodyDerivative& d, double h) {
    x.p_ned_m += h * d.p_dot;
    x.v_ned_mps += h * d.v_dot;
    x.q_ib.coeffs() += h * Eigen::Vector4d(d.q_dot(1), d.q_dot(2), d.q_dot(3), d.q_dot(0));
    x.q_ib.normalize();
    x.omega_b_radps += h * d.omega_dot;
    return x;
  };
  const double h = 1e-3;
  const int steps = static_cast<int>(std::round(f.lap_s / h));
  double worst_angle = 0.0;
  for (int i = 0; i < steps; ++i) {
    const double t = i * h;
    const auto k1 = deriv(s, t);
    const auto k2 = deriv(add(s, k1, h / 2), t + h / 2);
    const auto k3 = deriv(add(s, k2, h / 2), t + h / 2);
    const auto k4 = deriv(add(s, k3, h), t + h);
    RigidBodyDerivative sum;
    sum.p_dot = (k1.p_dot + 2 * k2.p_dot + 2 * k3.p_dot + k4.p_dot) / 6;
    sum.v_dot = (k1.v_dot + 2 * k2.v_dot + 2 * k3.v_dot + k4.v_dot) / 6;
    sum.q_dot = (k1.q_dot + 2 * k2.q_dot + 2 * k3.q_dot + k4.q_dot) / 6;
    sum.omega_dot = (k1.omega_dot + 2 * k2.omega_dot + 2 * k3.omega_dot + k4.omega_dot) / 6;
    s = add(s, sum, h);
    worst_angle = std::max(worst_angle, s.q_ib.angularDistance(ff(t + h).q_ib));
  }
  // Measured 3.9e-11 rad and 2.3e-9 m (RK4's own error); the bound is 1e-6 rad.
  EXPECT_LE(worst_angle, 1e-6);
  EXPECT_LE(worst_angle, 4e-10);
  EXPECT_LE((s.p_ned_m - eight.sample(steps * h).p_ned_m).norm(), 2.5e-8);
}

}  // namespace
}  // namespace flatflight::sim
