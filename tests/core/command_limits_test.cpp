#include "flatflight/core/command_limits.h"

#include <gtest/gtest.h>

#include <cmath>

#include "flatflight/core/position_controller.h"

namespace flatflight {
namespace {

TEST(CommandLimits, TooMuchThrustKeepsItsDirectionAndLosesMagnitude) {
  // 30 deg from up (inside the 35 deg limit), twice the thrust the rotors have: the direction
  // is kept, the magnitude is the largest thrust acceleration.
  const VehicleParams v;
  const double a_max = v.max_thrust_N / v.mass_kg;
  const Vec3 dir(std::sin(30.0 * kDegToRad), 0.0, -std::cos(30.0 * kDegToRad));
  const LimitedAcceleration l = limit_thrust_acceleration(2.0 * a_max * dir, v);
  EXPECT_TRUE(l.flags & kThrustSaturated);
  EXPECT_FALSE(l.flags & kTiltSaturated);
  EXPECT_NEAR(l.u_p_mps2.norm(), a_max, 1e-12);
  EXPECT_NEAR(l.u_p_mps2.normalized().dot(dir), 1.0, 1e-15);
}

TEST(CommandLimits, TooMuchTiltIsBroughtToTheLimitKeepingTheUpwardPart) {
  const VehicleParams v;
  const Vec3 u(20.0, 5.0, -9.0);  // 68 deg from up
  const LimitedAcceleration l = limit_thrust_acceleration(u, v);
  EXPECT_TRUE(l.flags & kTiltSaturated);
  EXPECT_NEAR(std::acos(-l.u_p_mps2.z() / l.u_p_mps2.norm()), v.max_tilt_rad, 1e-12);
  EXPECT_NEAR(l.u_p_mps2.z(), -9.0, 1e-12);
  // The horizontal part keeps its heading.
  EXPECT_NEAR(l.u_p_mps2.y() / l.u_p_mps2.x(), 5.0 / 20.0, 1e-12);
}

TEST(CommandLimits, AYawRateBeyondTheLimitIsClampedOnItsOwnSide) {
  // Turning either way: a rate beyond the limit keeps its sign (a clamp to +limit would turn a
  // saturated left turn into a right one), and one within it is untouched and unflagged.
  const VehicleParams v;
  for (double sign : {1.0, -1.0}) {
    std::uint32_t flags = 0;
    EXPECT_EQ(limit_yaw_rate(sign * 3.0 * v.max_yaw_rate_radps, v, flags),
              sign * v.max_yaw_rate_radps);
    EXPECT_TRUE(flags & kYawRateSaturated);
    flags = 0;
    EXPECT_EQ(limit_yaw_rate(sign * 0.5 * v.max_yaw_rate_radps, v, flags),
              sign * 0.5 * v.max_yaw_rate_radps);
    EXPECT_EQ(flags, 0u);
  }
}

}  // namespace
}  // namespace flatflight
