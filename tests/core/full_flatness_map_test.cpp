#include "flatflight/core/full_flatness_map.h"

#include <gtest/gtest.h>

#include "flatflight/core/rotation.h"
#include "flatflight/core/trajectories.h"

namespace flatflight {
namespace {

const Mat3 kJ = (Mat3() << 0.03, 0, 0.004, 0, 0.032, 0, 0.004, 0, 0.058).finished();

// An aggressive figure eight: 5 m x 5 m, flat, 6.28 s lap (about 11 m/s and 2 g), heading
// rotating with it, and a tilted circle with a constant heading rate.
std::vector<std::unique_ptr<Trajectory>> aggressive() {
  std::vector<std::unique_ptr<Trajectory>> out;
  FigureEightParams f;
  f.alpha_m = 5.0;
  f.beta_m = 5.0;
  f.gamma_m = 0.5;
  f.lap_s = 6.2832;
  f.heading.mode = HeadingProfile::Mode::kRotating;
  out.push_back(std::make_unique<FigureEight>(f));
  CircleParams c;
  c.radius_m = 5.0;
  c.period_s = 3.1416;
  c.heading.mode = HeadingProfile::Mode::kRate;
  c.heading.rate_radps = 0.7;
  out.push_back(std::make_unique<Circle>(c));
  return out;
}

Vec3 vee(const Mat3& W) { return Vec3(W(2, 1), W(0, 2), W(1, 0)); }

double relative(const Vec3& a, const Vec3& b) { return (a - b).norm() / std::max(1.0, b.norm()); }

TEST(FullFlatnessMap, RatesAndAccelerationsAreTheDerivativesOfTheReferenceAttitude) {
  // omega_b = vee(R^T R') and omega_b' by central differences, through large tilts.
  const double h = 1e-5;
  for (const auto& traj : aggressive())
    for (double t = 0.05; t < traj->period_s(); t += 0.137) {
      const auto ff = [&](double tt) {
        return full_feed_forward(traj->sample(tt), 0.8, 9.80665, kJ);
      };
      const FullFeedForward y = ff(t), a = ff(t - h), b = ff(t + h);
      ASSERT_EQ(y.status, MapStatus::kOk);
      const Mat3 R_dot = (b.R_ib - a.R_ib) / (2 * h);
      EXPECT_LE(relative(y.omega_b_radps, vee(y.R_ib.transpose() * R_dot)), 1e-6) << t;
      const Vec3 w_dot = (b.omega_b_radps - a.omega_b_radps) / (2 * h);
      EXPECT_LE(relative(y.omega_dot_b_radps2, w_dot), 1e-6) << t;
      EXPECT_NEAR(y.thrust_rate_Nps, (b.thrust_N - a.thrust_N) / (2 * h), 1e-5 * (1 + y.thrust_N));
      // The quaternion is the matrix, and the ZYX yaw is the reference heading.
      EXPECT_LE((y.q_ib.toRotationMatrix() - y.R_ib).norm(), 1e-12);
      EXPECT_NEAR(wrap_angle(euler_from_rotation(y.R_ib).yaw_rad - traj->sample(t).psi_rad), 0.0,
                  1e-12);
    }
}

TEST(FullFlatnessMap, AgreesWithThePapersEulerMapWhereBothApply) {
  for (const auto& traj : aggressive())
    for (double t = 0.0; t < traj->period_s(); t += 0.25) {
      const FlatOutput y = traj->sample(t);
      const FeedForward e = feed_forward(y, 0.8, 9.80665);
      const FullFeedForward f = full_feed_forward(y, 0.8, 9.80665, kJ);
      const Mat3 R = rotation_ib({e.command.roll_rad, e.command.pitch_rad, y.psi_rad});
      EXPECT_LE((R - f.R_ib).norm(), 1e-9) << t;
      EXPECT_LE((e.omega_b_radps - f.omega_b_radps).norm(), 1e-9) << t;
      EXPECT_NEAR(e.command.thrust_N, f.thrust_N, 1e-9);
    }
}

TEST(FullFlatnessMap, DirectionsInNedAndFrd) {
  // Accelerating north at 2 m/s^2, heading north: the nose pitches down (body x below the
  // horizon, +down in NED), thrust m sqrt(g^2 + 4) up and forward.
  FlatOutput y;
  y.a_ned_mps2 = Vec3(2.0, 0.0, 0.0);
  const FullFeedForward f = full_feed_forward(y, 1.0, 9.80665, kJ);
  EXPECT_GT(f.R_ib.col(0).z(), 0.0);
  EXPECT_LT(euler_from_rotation(f.R_ib).pitch_rad, 0.0);
  EXPECT_NEAR(f.thrust_N, std::hypot(9.80665, 2.0), 1e-12);
  // Jerk east while hovering north-facing: the vehicle starts rolling right (p > 0, FRD).
  FlatOutput z;
  z.j_ned_mps3 = Vec3(0.0, 1.0, 0.0);
  EXPECT_GT(full_feed_forward(z, 1.0, 9.80665, kJ).omega_b_radps.x(), 0.0);
  // A pure heading acceleration at hover needs torque J_zz psi'' about body z (and the Jxz
  // product about x).
  FlatOutput w;
  w.psi_accel_radps2 = 2.0;
  const FullFeedForward yaw = full_feed_forward(w, 1.0, 9.80665, kJ);
  EXPECT_NEAR(yaw.torque_b_Nm.z(), 0.058 * 2.0, 1e-12);
  EXPECT_NEAR(yaw.torque_b_Nm.x(), 0.004 * 2.0, 1e-12);
}

TEST(FullFlatnessMap, SingularCasesAreFlaggedWithoutNaN) {
  FlatOutput fall;
  fall.a_ned_mps2 = Vec3(0, 0, 9.80665);
  fall.j_ned_mps3 = Vec3(1, 2, 3);
  const FullFeedForward f = full_feed_forward(fall, 1.0, 9.80665, kJ);
  EXPECT_EQ(f.status, MapStatus::kFreeFall);
  EXPECT_TRUE(f.omega_b_radps.allFinite() && f.torque_b_Nm.allFinite());
  // The level attitude at the heading, every rate zero (the header's promise), and the same
  // attitude from reference_attitude alone.
  fall.psi_rad = 0.7;
  const FullFeedForward fh = full_feed_forward(fall, 1.0, 9.80665, kJ);
  EXPECT_LE((fh.R_ib - rotation_z(0.7)).norm(), 1e-15);
  EXPECT_LE((fh.q_ib.toRotationMatrix() - rotation_z(0.7)).norm(), 1e-15);
  EXPECT_EQ(fh.omega_b_radps.norm(), 0.0);
  EXPECT_EQ(fh.torque_b_Nm.norm(), 0.0);
  const ReferenceAttitude ra = reference_attitude(fall, 9.80665);
  EXPECT_EQ(ra.status, MapStatus::kFreeFall);
  EXPECT_LE((ra.R_ib - rotation_z(0.7)).norm(), 1e-15);
  FlatOutput side;  // thrust along east: a roll of 90 deg for a north heading
  side.a_ned_mps2 = Vec3(0, -20, 9.80665);
  const FullFeedForward s = full_feed_forward(side, 1.0, 9.80665, kJ);
  EXPECT_EQ(s.status, MapStatus::kRollSingular);
  EXPECT_TRUE(s.omega_dot_b_radps2.allFinite());
  EXPECT_LE((s.R_ib - Mat3::Identity()).norm(), 1e-15);  // level, heading north
  EXPECT_EQ(s.omega_b_radps.norm(), 0.0);
}

}  // namespace
}  // namespace flatflight
