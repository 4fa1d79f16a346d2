#include "flatflight/sim/environment.h"

#include "flatflight/core/rotation.h"
#include "flatflight/sim/motion_capture.h"
#include "support/matchers.h"

namespace flatflight::sim {
namespace {

TEST(Drag, OpposesTheAirRelativeVelocity) {
  DragParams d;
  d.enabled = true;
  const Mat3 R = rotation_ib({0.1, -0.2, 1.0});
  for (const Vec3& v : {Vec3(1, 0, 0), Vec3(0.3, -2, 0.5), Vec3(0, 0, 1)}) {
    const Vec3 F = drag_force_ned(d, v, Vec3(0.2, 0.1, 0.0), R);
    EXPECT_LT(F.dot(v - Vec3(0.2, 0.1, 0.0)), 0.0);
  }
  // Moving with the wind: no drag.
  EXPECT_LE(drag_force_ned(d, Vec3(1, 2, 0), Vec3(1, 2, 0), R).norm(), 1e-15);
  d.enabled = false;
  EXPECT_EQ(drag_force_ned(d, Vec3(5, 0, 0), Vec3::Zero(), R).norm(), 0.0);
}

TEST(Drag, RotorDragActsAlongTheBodyAxesOfATiltedYawedVehicle) {
  // Heading east (yaw 90 deg), nose up 30 deg, flying east at 1 m/s in still air. The body x
  // axis is (0, cos th, -sin th) and z is (0, sin th, cos th) in NED, so the air arrives as
  // v_b = (cos th, 0, sin th); rotor drag -diag(0.3, 0.3, 0.1) v_b back in NED has
  //   east = -(0.3 cos^2 th + 0.1 sin^2 th),   down = (0.3 - 0.1) sin th cos th.
  // Drag taken in NED instead (-0.3 v) would give east = -0.3 and no down component.
  DragParams d;
  d.enabled = true;
  d.rotor_drag_b_Nspm = Vec3(0.3, 0.3, 0.1);
  d.body_cda_m2 = 0.0;
  const double th = 30.0 * kDegToRad;
  const Mat3 R = rotation_ib({0.0, th, kPi / 2.0});
  const Vec3 F = drag_force_ned(d, Vec3(0.0, 1.0, 0.0), Vec3::Zero(), R);
  const double c = std::cos(th), s = std::sin(th);
  EXPECT_NEAR(F.x(), 0.0, 1e-12);
  EXPECT_NEAR(F.y(), -(0.3 * c * c + 0.1 * s * s), 1e-12);
  EXPECT_NEAR(F.z(), 0.2 * s * c, 1e-12);
  // Body drag is isotropic: 0.5 rho CdA |v| v against the motion, whatever the attitude.
  d.rotor_drag_b_Nspm.setZero();
  d.body_cda_m2 = 0.05;
  const Vec3 Fb = drag_force_ned(d, Vec3(0.0, 2.0, 0.0), Vec3::Zero(), R);
  EXPECT_NEAR(Fb.y(), -0.5 * d.air_density_kgpm3 * 0.05 * 4.0, 1e-12);
  EXPECT_NEAR(Fb.x(), 0.0, 1e-15);
}

TEST(RotorAero, DragGrowsWithTheRotorSpeedAndActsInTheBodyFrame) {
  // Level, heading north, flying north at 10 m/s in still air: the air arrives along body x.
  RotorAeroParams p;
  p.translational_lift_Ns2pm2 = 0.0;
  p.parasitic_b_Ns2pm2.setZero();
  const Mat3 level = Mat3::Identity();
  const Vec3 v(10.0, 0.0, 0.0);
  const Vec3 slow = rotor_aero_force_ned(p, v, Vec3::Zero(), level, 4000.0);
  const Vec3 fast = rotor_aero_force_ned(p, v, Vec3::Zero(), level, 8000.0);
  EXPECT_NEAR(slow.x(), -4000.0 * p.rotor_drag_inplane * 10.0, 1e-12);  // against the motion
  EXPECT_NEAR(fast.x(), 2.0 * slow.x(), 1e-12);                         // twice the speed, twice
  EXPECT_NEAR(slow.y(), 0.0, 1e-15);
  EXPECT_NEAR(slow.z(), 0.0, 1e-15);
  // Climbing (v up = -down) meets the axial coefficient, pushing down.
  const Vec3 climb = rotor_aero_force_ned(p, Vec3(0, 0, -2.0), Vec3::Zero(), level, 4000.0);
  EXPECT_NEAR(climb.z(), 4000.0 * p.rotor_drag_axial * 2.0, 1e-12);
  // Rolled 90 deg right (body y points down, body z west): flying east the air is axial.
  const Mat3 rolled = rotation_ib({kPi / 2.0, 0.0, 0.0});
  const Vec3 east = rotor_aero_force_ned(p, Vec3(0, 3.0, 0), Vec3::Zero(), rolled, 4000.0);
  EXPECT_NEAR(east.y(), -4000.0 * p.rotor_drag_axial * 3.0, 1e-12);
  // Moving with the wind: nothing.
  EXPECT_LE(rotor_aero_force_ned(p, v, v, level, 4000.0).norm(), 1e-15);
}

TEST(RotorAero, TranslationalLiftPushesAlongTheThrustAndParasiticDragPerAxis) {
  RotorAeroParams p;
  p.rotor_drag_inplane = p.rotor_drag_axial = 0.0;
  p.parasitic_b_Ns2pm2.setZero();
  // Pitched 30 deg nose down, flying north at 8 m/s: the in-plane airspeed is 8 cos 30, and the
  // lift is along the body -z axis, which leans north and points up.
  const double th = -30.0 * kDegToRad;
  const Mat3 R = rotation_ib({0.0, th, 0.0});
  const Vec3 f = rotor_aero_force_ned(p, Vec3(8.0, 0, 0), Vec3::Zero(), R, 4000.0);
  const double lift = p.translational_lift_Ns2pm2 * std::pow(8.0 * std::cos(th), 2);
  EXPECT_TRUE(testing::AllNear(f, -lift * R.col(2), 1e-12)) << f.transpose();
  EXPECT_LT(f.z(), 0.0);  // up
  EXPECT_GT(f.x(), 0.0);  // forward: along the tilted thrust
  // Parasitic: edge-on area along body z twice that along x; quadratic in the airspeed.
  RotorAeroParams q;
  q.rotor_drag_inplane = q.rotor_drag_axial = q.translational_lift_Ns2pm2 = 0.0;
  q.parasitic_b_Ns2pm2 = Vec3(0.006, 0.006, 0.012);
  const Mat3 I = Mat3::Identity();
  EXPECT_NEAR(rotor_aero_force_ned(q, Vec3(5, 0, 0), Vec3::Zero(), I, 0.0).x(), -0.006 * 25, 1e-12);
  EXPECT_NEAR(rotor_aero_force_ned(q, Vec3(0, 0, 5), Vec3::Zero(), I, 0.0).z(), -0.012 * 25, 1e-12);
  EXPECT_NEAR(rotor_aero_force_ned(q, Vec3(10, 0, 0), Vec3::Zero(), I, 0.0).x(), -0.006 * 100,
              1e-12);
}

TEST(Wind, GustsHaveTheConfiguredStatisticsAndAreSeeded) {
  WindParams p;
  p.enabled = true;
  p.mean_ned_mps = Vec3(1.0, -0.5, 0.0);
  p.gust_sigma_mps = 0.4;
  p.gust_tau_s = 0.5;
  WindModel a(p, 42), b(p, 42), c(p, 43);
  Vec3 sum = Vec3::Zero(), sq = Vec3::Zero();
  const int n = 200000;
  bool differs = false;
  for (int i = 0; i < n; ++i) {
    const Vec3 wa = a.advance(0.01), wb = b.advance(0.01), wc = c.advance(0.01);
    ASSERT_EQ(wa, wb);
    differs |= (wa != wc);
    sum += wa;
    sq += (wa - p.mean_ned_mps).cwiseAbs2();
  }
  EXPECT_TRUE(differs);
  // n dt / tau = 4000 correlation times: the sample mean is within ~3 sigma/sqrt(2000).
  EXPECT_TRUE(flatflight::testing::AllNear(sum / n, p.mean_ned_mps, 0.04));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(std::sqrt(sq(i) / n), p.gust_sigma_mps, 0.04);
}

TEST(MotionCapture, DeliversTheStateAfterTheLatency) {
  MotionCaptureParams p;
  p.enabled = true;
  p.position_sigma_m = p.velocity_sigma_mps = p.attitude_sigma_rad = 0.0;
  p.latency_s = 0.02;
  MotionCapture m(p, 1e-3, 1);
  // Heading 0.01 k rad at step k, the attitude given as the plant's state holds it (w, x, y, z).
  for (int k = 0; k <= 100; ++k) {
    const double a = 0.01 * k;
    m.push(Vec3(k, 0, 0), Vec3::Zero(), Eigen::Vector4d(std::cos(a / 2), 0, 0, std::sin(a / 2)));
  }
  const Measurement got = m.read();
  EXPECT_DOUBLE_EQ(got.x(0), 80.0);
  EXPECT_NEAR(got.attitude.yaw_rad, 0.8, 1e-12);
  EXPECT_NEAR(got.x(6), 0.8, 1e-12);
  EXPECT_NEAR(got.attitude.roll_rad, 0.0, 1e-12);
}

TEST(MotionCapture, NoiseHasTheConfiguredSpread) {
  MotionCaptureParams p;
  p.enabled = true;
  p.latency_s = 0.0;
  p.position_sigma_m = 0.01;
  MotionCapture m(p, 1e-3, 9);
  m.push(Vec3::Zero(), Vec3::Zero(), Eigen::Vector4d(1, 0, 0, 0));
  double sq = 0;
  const int n = 50000;
  for (int i = 0; i < n; ++i) sq += std::pow(m.read().x(1), 2);
  EXPECT_NEAR(std::sqrt(sq / n), 0.01, 0.0005);
}

}  // namespace
}  // namespace flatflight::sim
