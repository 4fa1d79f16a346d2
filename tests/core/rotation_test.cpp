#include "flatflight/core/rotation.h"

#include <Eigen/Geometry>
#include <random>

#include "support/matchers.h"

namespace flatflight {
namespace {
using testing::AllNear;
using testing::kRoundOff;

TEST(Rotation, IsEq5AndOrthonormal) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-kPi, kPi), h(-1.5, 1.5);
  for (int i = 0; i < 1000; ++i) {
    const EulerAngles e{u(rng), h(rng), u(rng)};
    const Mat3 R = rotation_ib(e);
    EXPECT_TRUE(AllNear(R * R.transpose(), Mat3::Identity(), kRoundOff));
    EXPECT_NEAR(R.determinant(), 1.0, kRoundOff);
    // Active rotations composed as Rz Ry Rx (docs/paper.md, erratum 1).
    const Mat3 expected = (Eigen::AngleAxisd(e.yaw_rad, Vec3::UnitZ()) *
                           Eigen::AngleAxisd(e.pitch_rad, Vec3::UnitY()) *
                           Eigen::AngleAxisd(e.roll_rad, Vec3::UnitX()))
                              .toRotationMatrix();
    EXPECT_TRUE(AllNear(R, expected, kRoundOff));
    const EulerAngles back = euler_from_rotation(R);
    EXPECT_NEAR(back.roll_rad, e.roll_rad, 1e-9);
    EXPECT_NEAR(back.pitch_rad, e.pitch_rad, 1e-9);
    EXPECT_NEAR(back.yaw_rad, e.yaw_rad, 1e-9);
  }
}

TEST(Rotation, PositivePitchTiltsNoseUpAndThrustBackwards) {
  // Thrust along -z_b: with positive pitch (nose up) it points north-up-backwards (south).
  const Vec3 thrust_dir = rotation_ib({0.0, 0.2, 0.0}) * Vec3(0, 0, -1);
  EXPECT_LT(thrust_dir.x(), 0.0);
  // Positive roll (right wing down) pushes east.
  EXPECT_GT((rotation_ib({0.2, 0.0, 0.0}) * Vec3(0, 0, -1)).y(), 0.0);
}

TEST(Rotation, EulerRatesRoundTrip) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-3.0, 3.0), h(-1.4, 1.4);
  for (int i = 0; i < 1000; ++i) {
    const EulerAngles e{u(rng), h(rng), u(rng)};
    const Vec3 w(u(rng), u(rng), u(rng));
    EXPECT_TRUE(
        AllNear(body_rates_from_euler_rates(e, euler_rates_from_body_rates(e, w)), w, 1e-9));
  }
}

TEST(Rotation, EulerRatesMatchFiniteDifferenceOfRotation) {
  // R' = R [w]x for body rates w; the Euler rates of eq. (11) must reproduce it.
  const EulerAngles e{0.3, -0.4, 2.0};
  const Vec3 w(0.5, -0.2, 0.9);
  const Vec3 d = euler_rates_from_body_rates(e, w);
  const double h = 1e-6;
  const Mat3 Rp =
      rotation_ib({e.roll_rad + h * d.x(), e.pitch_rad + h * d.y(), e.yaw_rad + h * d.z()});
  const Mat3 Rm =
      rotation_ib({e.roll_rad - h * d.x(), e.pitch_rad - h * d.y(), e.yaw_rad - h * d.z()});
  EXPECT_TRUE(AllNear((Rp - Rm) / (2 * h), rotation_ib(e) * skew(w), 1e-8));
}

TEST(Rotation, WrapAngleRange) {
  EXPECT_DOUBLE_EQ(wrap_angle(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(-kPi), kPi);
  EXPECT_NEAR(wrap_angle(3 * kPi + 0.1), -kPi + 0.1, 1e-12);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-100.0, 100.0);
  for (int i = 0; i < 1000; ++i) {
    const double a = u(rng), w = wrap_angle(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    EXPECT_NEAR(std::remainder(a - w, 2 * kPi), 0.0, 1e-9);
  }
}

}  // namespace
}  // namespace flatflight
