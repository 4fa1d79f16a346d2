#include "flatflight/core/tilt_prioritized_attitude.h"

#include <gtest/gtest.h>

#include <cmath>

#include "flatflight/core/rotation.h"
#include "support/matchers.h"

namespace flatflight {
namespace {

using Eigen::AngleAxisd;
using Eigen::Quaterniond;

TEST(TiltPrioritizedAttitude, SmallErrorsGiveTheGainsTimesTheRotationVector) {
  const Quaterniond q(AngleAxisd(0.7, Vec3(0.3, -0.5, 0.8).normalized()));
  const Vec3 e(2e-7, -1e-7, 3e-7);  // rotation vector of the error, body frame
  const Quaterniond q_d = q * Quaterniond(AngleAxisd(e.norm(), e.normalized()));
  const Vec3 w = tilt_prioritized_rate_setpoint(q, q_d, 8.0, 3.0);
  // Second-order terms are of size k |e|^2 ~ 1e-12.
  EXPECT_TRUE(flatflight::testing::AllNear(w, Vec3(8.0 * e.x(), 8.0 * e.y(), 3.0 * e.z()), 1e-11));
}

TEST(TiltPrioritizedAttitude, TheSignOfTheQuaternionDoesNotMatterAndYawTurnsTheShortWay) {
  const Quaterniond q = Quaterniond::Identity();
  for (double yaw_deg : {170.0, 190.0, -170.0, 350.0}) {
    const Quaterniond q_d(rotation_z(yaw_deg * kDegToRad));
    const Quaterniond minus(-q_d.w(), -q_d.x(), -q_d.y(), -q_d.z());
    const Vec3 a = tilt_prioritized_rate_setpoint(q, q_d, 8.0, 3.0);
    const Vec3 b = tilt_prioritized_rate_setpoint(q, minus, 8.0, 3.0);
    EXPECT_TRUE(flatflight::testing::AllNear(a, b, 1e-15)) << yaw_deg;
    // The short way: +170 and -190 turn positive, the others negative.
    const double short_way = std::remainder(yaw_deg, 360.0);
    EXPECT_GT(a.z() * short_way, 0.0) << yaw_deg;
    EXPECT_NEAR(a.head<2>().norm(), 0.0, 1e-12) << yaw_deg;  // no tilt error, no tilt rate
  }
}

TEST(TiltPrioritizedAttitude, TheTiltRateDependsOnlyOnTheThrustAxisNotOnTheYawError) {
  // Desired attitudes that share the thrust axis (they differ by a turn about it) ask for the
  // same tilt rate, 2 k sin(theta / 2) towards the desired axis: the yaw never slows the tilt.
  const Quaterniond q(AngleAxisd(0.4, Vec3::UnitZ()));
  const Quaterniond tilt(AngleAxisd(0.6, Vec3(1.0, 1.0, 0.0).normalized()));
  const Vec3 z_now = q * Vec3::UnitZ();
  for (double alpha : {0.0, 0.5, 1.5, 3.0}) {
    const Quaterniond q_d = q * tilt * Quaterniond(AngleAxisd(alpha, Vec3::UnitZ()));
    const Vec3 w = tilt_prioritized_rate_setpoint(q, q_d, 8.0, 3.0);
    const double theta = std::acos(z_now.dot(q_d * Vec3::UnitZ()));
    EXPECT_NEAR(w.head<2>().norm(), 2.0 * 8.0 * std::sin(0.5 * theta), 1e-12) << alpha;
    // Towards the desired axis: turning the body z axis by w_xy dt brings it closer.
    const Vec3 w_xy(w.x(), w.y(), 0.0);
    const Vec3 z_next =
        q * (Quaterniond(AngleAxisd(1e-4 * w_xy.norm(), w_xy.normalized())) * Vec3::UnitZ());
    EXPECT_GT(z_next.dot(q_d * Vec3::UnitZ()), z_now.dot(q_d * Vec3::UnitZ())) << alpha;
  }
}

TEST(TiltPrioritizedAttitude, AFeedForwardRateIsCarriedIntoTheCurrentBodyFrame) {
  const Quaterniond q(AngleAxisd(0.3, Vec3::UnitX()));
  EXPECT_TRUE(flatflight::testing::AllNear(desired_to_current_body(q, q, Vec3(1, 2, 3)),
                                           Vec3(1, 2, 3), 1e-15));
  // Desired = current turned 90 deg about z: the desired x axis is the current y axis.
  const Quaterniond q_d = q * Quaterniond(AngleAxisd(kPi / 2, Vec3::UnitZ()));
  EXPECT_TRUE(flatflight::testing::AllNear(desired_to_current_body(q, q_d, Vec3::UnitX()),
                                           Vec3::UnitY(), 1e-15));
}

}  // namespace
}  // namespace flatflight
