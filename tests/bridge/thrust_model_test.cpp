#include "flatflight/bridge/thrust_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "flatflight/core/errors.h"

namespace flatflight::bridge {
namespace {

TEST(ThrustCurve, HoverThrottleHoldsTheWeightAndTheInverseIsExact) {
  for (double f : {0.0, 0.3, 1.0}) {
    ThrustCurveParams p;
    p.hover_throttle = 0.35;
    p.curve_factor = f;
    const ThrustCurve c(p, 1.5, 9.81);
    EXPECT_NEAR(c.thrust_N(0.35), 1.5 * 9.81, 1e-12) << f;
    EXPECT_NEAR(c.throttle(1.5 * 9.81).throttle, 0.35, 1e-12) << f;
    for (double u = 0.0; u <= 1.0; u += 0.05)
      EXPECT_NEAR(c.throttle(c.thrust_N(u)).throttle, u, 1e-12) << f;
    EXPECT_NEAR(c.thrust_N(1.0), c.max_thrust_N(), 1e-12);
  }
  // A quadratic curve needs more throttle than a linear one for half the maximum thrust.
  ThrustCurveParams lin, quad;
  quad.curve_factor = 1.0;
  const ThrustCurve L(lin, 1.0, 9.81), Q(quad, 1.0, 9.81);
  EXPECT_GT(Q.throttle(0.5 * Q.max_thrust_N()).throttle,
            L.throttle(0.5 * L.max_thrust_N()).throttle);
}

TEST(ThrustCurve, NanAndOutOfRangeThrustAreNeverSent) {
  const ThrustCurve c(ThrustCurveParams{}, 1.0, 9.81);
  const Throttle nan = c.throttle(std::numeric_limits<double>::quiet_NaN());
  EXPECT_TRUE(nan.flags & kThrottleInvalid);
  EXPECT_TRUE(std::isfinite(nan.throttle));
  const Throttle high = c.throttle(1e6);
  EXPECT_TRUE(high.flags & kThrottleClamped);
  EXPECT_EQ(high.throttle, 1.0);
  const Throttle low = c.throttle(-3.0);
  EXPECT_TRUE(low.flags & kThrottleClamped);
  EXPECT_EQ(low.throttle, 0.0);
  ThrustCurveParams bad;
  bad.hover_throttle = 1.2;
  EXPECT_THROW(ThrustCurve(bad, 1.0, 9.81), ConfigError);
}

TEST(HoverThrustEstimator, LearnsABatterySagFromTheVerticalAcceleration) {
  // The vehicle hovers at a true hover fraction of 0.42 (believed 0.5); the controller holds
  // altitude so the sent fraction wanders around the true one; the accelerometer is noisy.
  const double g = 9.81, truth = 0.42;
  HoverThrustEstimator est(HoverEstimatorParams{}, g);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 0.5), wander(0.0, 0.03);
  for (int i = 0; i < 500; ++i) {  // 5 s at 100 Hz
    const double k = truth + wander(rng);
    est.update(0.01, k, g * (k / truth - 1.0) + noise(rng));
  }
  EXPECT_NEAR(est.hover_fraction(), truth, 0.01);
  EXPECT_LT(est.std_dev(), 0.01);
  // Bad samples change nothing.
  const double before = est.hover_fraction();
  EXPECT_FALSE(est.update(0.01, std::numeric_limits<double>::quiet_NaN(), 0.0));
  EXPECT_FALSE(est.update(0.0, 0.4, 0.0));
  EXPECT_FALSE(est.update(0.01, 0.4, 500.0));  // a crash-sized spike is gated
  EXPECT_EQ(est.hover_fraction(), before);
}

}  // namespace
}  // namespace flatflight::bridge
