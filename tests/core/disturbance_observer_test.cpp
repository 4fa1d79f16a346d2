#include "flatflight/core/disturbance_observer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "flatflight/core/rotation.h"

namespace flatflight {
namespace {

constexpr double kGravity_mps2 = 9.80665;
constexpr double kPointMass_kg = 0.8;
constexpr double kDt = 0.01;

// A point mass flown at 100 Hz with the thrust T along body -z of R, its thrust lagging the
// command by tau (exactly), in an external acceleration d(t): what the observer sees.
struct PointMass {
  Vec3 v = Vec3::Zero();
  double thrust_N = kPointMass_kg * kGravity_mps2;
  double tau_s = 0.0;
  void fly(double thrust_cmd_N, const Mat3& R, const Vec3& d, double dt) {
    constexpr int kSub = 100;
    for (int i = 0; i < kSub; ++i) {
      const double h = dt / kSub;
      if (tau_s > 0.0)
        thrust_N += (thrust_cmd_N - thrust_N) * (1.0 - std::exp(-h / tau_s));
      else
        thrust_N = thrust_cmd_N;
      v += h * (-(thrust_N / kPointMass_kg) * R.col(2) + kGravity_mps2 * Vec3::UnitZ() + d);
    }
  }
};

// On, with the racer's derived bandwidth (0.8 of its 25 rad/s attitude loop) and no lag.
DisturbanceParams on() {
  DisturbanceParams p;
  p.enabled = true;
  p.bandwidth_radps = 20.0;
  p.thrust_lag_s = 0.0;
  return p;
}

TEST(DisturbanceObserver, FindsAConstantPushInItsDirection) {
  // A wind pushing north-east and down, on a vehicle tilted 20 deg right: after 1.5 s (12 / w)
  // the estimate is the push within 1%, in its direction (not the thrust's, not mirrored).
  DisturbanceObserver obs(on());
  PointMass body;
  const Mat3 R = rotation_ib({20.0 * kDegToRad, 0.0, 0.5});
  const Vec3 d(0.8, 0.6, 0.3);
  const double T = kPointMass_kg * kGravity_mps2 / R(2, 2);
  obs.update(0.0, T, R, body.v, kPointMass_kg, kGravity_mps2, false);
  for (int k = 0; k < 150; ++k) {
    body.fly(T, R, d, kDt);
    obs.update(kDt, T, R, body.v, kPointMass_kg, kGravity_mps2, false);
  }
  EXPECT_LE((obs.estimate().accel_ned_mps2 - d).norm(), 0.01 * d.norm())
      << obs.estimate().accel_ned_mps2.transpose();
  EXPECT_LE(obs.estimate().rate_ned_mps3.norm(), 0.05);
}

TEST(DisturbanceObserver, AMassErrorIsAnAccelerationAlongTheThrust) {
  // The vehicle 10% heavier than believed, hovering on the believed hover thrust: it sinks, and
  // the estimate is the missing tenth of the thrust acceleration, pointing down.
  DisturbanceObserver obs(on());
  Vec3 v = Vec3::Zero();
  const double believed = kPointMass_kg, real = 1.1 * kPointMass_kg, T = believed * kGravity_mps2;
  obs.update(0.0, T, Mat3::Identity(), v, believed, kGravity_mps2, false);
  for (int k = 0; k < 200; ++k) {
    v += kDt * Vec3(0, 0, kGravity_mps2 - T / real);
    obs.update(kDt, T, Mat3::Identity(), v, believed, kGravity_mps2, false);
  }
  const double expected_down = T / believed - T / real;  // 0.89 m/s^2
  EXPECT_NEAR(obs.estimate().accel_ned_mps2.z(), expected_down, 0.01 * expected_down);
  EXPECT_NEAR(obs.estimate().accel_ned_mps2.head<2>().norm(), 0.0, 1e-9);
}

TEST(DisturbanceObserver, TracksARampWithItsRateAndPredictsAhead) {
  // d grows 2 m/s^3 north (a drag building up as the vehicle speeds up): the third-order
  // observer has no steady lag on a ramp, and its rate is the ramp's.
  DisturbanceObserver obs(on());
  PointMass body;
  const Mat3 I = Mat3::Identity();
  obs.update(0.0, kPointMass_kg * kGravity_mps2, I, body.v, kPointMass_kg, kGravity_mps2, false);
  double t = 0.0;
  for (int k = 0; k < 200; ++k) {
    body.fly(kPointMass_kg * kGravity_mps2, I, Vec3(2.0 * (t + kDt / 2), 0, 0), kDt);
    t += kDt;
    obs.update(kDt, kPointMass_kg * kGravity_mps2, I, body.v, kPointMass_kg, kGravity_mps2, false);
  }
  EXPECT_NEAR(obs.estimate().rate_ned_mps3.x(), 2.0, 0.02);
  EXPECT_NEAR(obs.estimate().accel_ned_mps2.x(), 2.0 * t, 0.02);
  EXPECT_NEAR(obs.predicted(0.1).x(), 2.0 * (t + 0.1), 0.03);
}

TEST(DisturbanceObserver, TheThrustLagIsNotADisturbance) {
  // A thrust step of 50% on a vehicle whose thrust follows with 30 ms: told the lag, the
  // observer sees no disturbance; told none, it sees a phantom one (measured 0.58 m/s^2, an
  // eighth of the step).
  const auto peak = [](double told_lag_s) {
    DisturbanceParams p = on();
    p.thrust_lag_s = told_lag_s;
    DisturbanceObserver obs(p);
    PointMass body;
    body.tau_s = 0.03;
    const Mat3 I = Mat3::Identity();
    obs.update(0.0, kPointMass_kg * kGravity_mps2, I, body.v, kPointMass_kg, kGravity_mps2, false);
    double worst = 0.0;
    for (int k = 0; k < 100; ++k) {
      body.fly(1.5 * kPointMass_kg * kGravity_mps2, I, Vec3::Zero(), kDt);
      obs.update(kDt, 1.5 * kPointMass_kg * kGravity_mps2, I, body.v, kPointMass_kg, kGravity_mps2,
                 false);
      worst = std::max(worst, obs.estimate().accel_ned_mps2.norm());
    }
    return worst;
  };
  EXPECT_LE(peak(0.03), 0.01);
  EXPECT_GE(peak(0.0), 0.4);
}

TEST(DisturbanceObserver, IsBoundedFrozenUnderSaturationAndReset) {
  DisturbanceParams p = on();
  p.max_accel_mps2 = 3.0;
  DisturbanceObserver obs(p);
  PointMass body;
  const Mat3 I = Mat3::Identity();
  obs.update(0.0, kPointMass_kg * kGravity_mps2, I, body.v, kPointMass_kg, kGravity_mps2, false);
  for (int k = 0; k < 300; ++k) {
    body.fly(kPointMass_kg * kGravity_mps2, I, Vec3(40.0, 0, 0), kDt);
    obs.update(kDt, kPointMass_kg * kGravity_mps2, I, body.v, kPointMass_kg, kGravity_mps2, false);
    ASSERT_LE(obs.estimate().accel_ned_mps2.norm(), 3.0 + 1e-12);
    ASSERT_LE(obs.predicted(0.5).norm(), 3.0 + 1e-12);
  }
  EXPECT_NEAR(obs.estimate().accel_ned_mps2.x(), 3.0, 1e-9);
  // Within the bound it settles on the push; then saturated, what the vehicle does (no thrust,
  // thrown about) is not learnt and the estimate holds; unfrozen in the same push it goes on
  // from there without a jump (v^ followed v).
  const Vec3 push(1.0, -0.5, 0.2);
  for (int k = 0; k < 100; ++k) {
    body.fly(kPointMass_kg * kGravity_mps2, I, push, kDt);
    obs.update(kDt, kPointMass_kg * kGravity_mps2, I, body.v, kPointMass_kg, kGravity_mps2, false);
  }
  const Vec3 held = obs.estimate().accel_ned_mps2;
  EXPECT_LE((held - push).norm(), 1e-3);
  for (int k = 0; k < 100; ++k) {
    body.fly(0.0, I, Vec3(-40.0, 5.0, 0), kDt);
    obs.update(kDt, kPointMass_kg * kGravity_mps2, I, body.v, kPointMass_kg, kGravity_mps2, true);
  }
  EXPECT_EQ(obs.estimate().accel_ned_mps2, held);
  EXPECT_EQ(obs.estimate().rate_ned_mps3, Vec3::Zero());
  EXPECT_EQ(obs.estimate().rate2_ned_mps4, Vec3::Zero());
  for (int k = 0; k < 20; ++k) {
    body.fly(kPointMass_kg * kGravity_mps2, I, push, kDt);
    obs.update(kDt, kPointMass_kg * kGravity_mps2, I, body.v, kPointMass_kg, kGravity_mps2, false);
    ASSERT_LE((obs.estimate().accel_ned_mps2 - push).norm(), 1e-3) << k;
  }
  obs.reset();
  EXPECT_EQ(obs.estimate().accel_ned_mps2, Vec3::Zero());
  EXPECT_EQ(obs.predicted(1.0), Vec3::Zero());
}

TEST(DisturbanceObserver, VelocityNoisePassesAsItsBandwidthSays) {
  // 1 cm/s of white velocity noise at 100 Hz (the motion capture's), no disturbance: the
  // estimate's spread at 20 rad/s is 0.2 m/s^2 (measured 0.202), at half the bandwidth 0.073.
  const auto spread = [](double w) {
    DisturbanceParams p = on();
    p.bandwidth_radps = w;
    DisturbanceObserver obs(p);
    std::mt19937_64 rng(3);
    std::normal_distribution<double> n(0.0, 0.01);
    const Mat3 I = Mat3::Identity();
    double sum2 = 0.0;
    int count = 0;
    obs.update(0.0, kPointMass_kg * kGravity_mps2, I, Vec3::Zero(), kPointMass_kg, kGravity_mps2,
               false);
    for (int k = 0; k < 6000; ++k) {
      obs.update(kDt, kPointMass_kg * kGravity_mps2, I, Vec3(n(rng), n(rng), n(rng)), kPointMass_kg,
                 kGravity_mps2, false);
      if (k > 500) sum2 += obs.estimate().accel_ned_mps2.squaredNorm(), ++count;
    }
    return std::sqrt(sum2 / (3.0 * count));
  };
  const double s20 = spread(20.0), s10 = spread(10.0);
  EXPECT_LE(s20, 0.23) << s20;
  EXPECT_GE(s20, 0.17) << s20;
  EXPECT_LE(s10, 0.085) << s10;
  EXPECT_GE(s20, 2.0 * s10) << s10;
}

TEST(DisturbanceObserver, FollowsARotatingDragAsItsModelOrderSays) {
  // A 3 m/s^2 disturbance turning at 2 rad/s (the drag of the aggressive suite's 10 m/s
  // circle): the quadratic model's error is about 4 (W / w)^3 of it, 0.4% at 20 rad/s and 3.2%
  // at 10 rad/s (measured 0.34% and 2.8%); a ramp model would err 3% and 12%.
  const auto worst = [](double w) {
    DisturbanceParams p = on();
    p.bandwidth_radps = w;
    DisturbanceObserver obs(p);
    PointMass body;
    const Mat3 I = Mat3::Identity();
    const auto d = [](double t) {
      return Vec3(3.0 * std::cos(2.0 * t), 3.0 * std::sin(2.0 * t), 0);
    };
    obs.update(0.0, kPointMass_kg * kGravity_mps2, I, body.v, kPointMass_kg, kGravity_mps2, false);
    double err = 0.0;
    for (int k = 0; k < 1000; ++k) {
      const double t = k * kDt;
      for (int i = 0; i < 100; ++i) body.v += kDt / 100 * d(t + (i + 0.5) * kDt / 100);
      obs.update(kDt, kPointMass_kg * kGravity_mps2, I, body.v, kPointMass_kg, kGravity_mps2,
                 false);
      if (k > 300) err = std::max(err, (obs.estimate().accel_ned_mps2 - d(t + kDt)).norm());
    }
    return err;
  };
  const double e20 = worst(20.0), e10 = worst(10.0);
  EXPECT_LE(e20, 0.013) << e20;
  EXPECT_LE(e10, 0.1) << e10;
}

TEST(DisturbanceObserver, AGapInTheMeasurementsRestartsItWithoutAJump) {
  DisturbanceObserver obs(on());
  const Mat3 I = Mat3::Identity();
  obs.update(0.0, kPointMass_kg * kGravity_mps2, I, Vec3::Zero(), kPointMass_kg, kGravity_mps2,
             false);
  obs.update(0.5, kPointMass_kg * kGravity_mps2, I, Vec3(3.0, 0, 0), kPointMass_kg, kGravity_mps2,
             false);  // 0.5 s: w dt = 4
  EXPECT_EQ(obs.estimate().accel_ned_mps2, Vec3::Zero());
  obs.update(kDt, kPointMass_kg * kGravity_mps2, I, Vec3(3.0, 0, 0), kPointMass_kg, kGravity_mps2,
             false);
  EXPECT_LE(obs.estimate().accel_ned_mps2.norm(), 1e-12);
}

TEST(DisturbanceParams, ValidationNamesTheField) {
  DisturbanceParams p;
  p.bandwidth_radps = 0.0;
  EXPECT_NE(p.validate().find("bandwidth_radps"), std::string::npos);
  p = {};
  p.max_accel_mps2 = -1.0;
  EXPECT_NE(p.validate().find("max_accel_mps2"), std::string::npos);
  p = {};
  p.lead_s = std::nan("");
  EXPECT_NE(p.validate().find("lead_s"), std::string::npos);
  EXPECT_EQ(DisturbanceParams{}.validate(), "");
}

}  // namespace
}  // namespace flatflight
