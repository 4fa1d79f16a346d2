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

}  // namespace
}  // namespace flatflight::sim
