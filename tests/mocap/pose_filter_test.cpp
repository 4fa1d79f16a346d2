#include "flatflight/mocap/pose_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace flatflight::mocap {
namespace {

// A circle of radius 1 m at 3 m/s (9 m/s^2), measured at 100 Hz with 0.5 mm of noise: the
// velocity's error over the second lap, rms and max.
struct Errors {
  double rms = 0.0, max = 0.0;
};
Errors circle_velocity_errors(const PoseFilterParams& p, double noise_m) {
  PoseFilter f(p);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, noise_m);
  const double w = 3.0;
  double sum = 0.0, worst = 0.0;
  int count = 0;
  for (int k = 0; k < 400; ++k) {
    const double t = 0.01 * k;
    const Vec3 p_true(std::cos(w * t), std::sin(w * t), -1.0);
    const Vec3 v_true(-w * std::sin(w * t), w * std::cos(w * t), 0.0);
    const FilteredPose& s =
        f.push(t, p_true + Vec3(n(rng), n(rng), n(rng)), Eigen::Quaterniond::Identity());
    if (t < 2.0) continue;
    const double e = (s.v_mps - v_true).norm();
    sum += e * e;
    worst = std::max(worst, e);
    ++count;
  }
  return {std::sqrt(sum / count), worst};
}

TEST(PoseFilter, VelocityOfACircleFromPositionsAlone) {
  const Errors e = circle_velocity_errors({}, 0.0005);
  // Measured: 0.037 m/s rms, 0.078 max (the lag behind the turn and the noise); differences of
  // two samples would give 0.07 m/s of noise alone.
  EXPECT_LT(e.rms, 0.045);
  EXPECT_LT(e.max, 0.095);
  // Too little process noise lags the turn: the same circle at a tenth of it (0.12 m/s rms).
  PoseFilterParams slow;
  slow.jerk_noise = 0.4;
  EXPECT_GT(circle_velocity_errors(slow, 0.0005).rms, 2.0 * e.rms);
}

TEST(PoseFilter, BodyRatesFromConsecutiveAttitudesInTheBodysAxes) {
  PoseFilter f;
  // Pitched up 30 deg, turning about world down at 1 rad/s: in the body's axes the rate has a
  // forward part -sin(30 deg) and a down part cos(30 deg).
  const double pitch = M_PI / 6;
  for (int k = 0; k < 10; ++k) {
    const double t = 0.01 * k;
    const Eigen::Quaterniond q =
        Eigen::AngleAxisd(1.0 * t, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY());
    f.push(t, Vec3::Zero(), q);
  }
  EXPECT_TRUE(f.state().omega_b_radps.isApprox(Vec3(-std::sin(pitch), 0.0, std::cos(pitch)), 1e-6))
      << f.state().omega_b_radps.transpose();
}

TEST(PoseFilter, AGapOrAStepBackStartsAgain) {
  PoseFilter f;
  f.push(0.00, Vec3(0, 0, 0), Eigen::Quaterniond::Identity());
  f.push(0.01, Vec3(0.02, 0, 0), Eigen::Quaterniond::Identity());
  EXPECT_TRUE(f.state().velocity_valid);
  EXPECT_GT(f.state().v_mps.x(), 1.0);
  f.push(0.50, Vec3(5, 0, 0), Eigen::Quaterniond::Identity());  // 0.49 s gap: not 10 m/s
  EXPECT_FALSE(f.state().velocity_valid);
  EXPECT_EQ(f.state().v_mps, Vec3::Zero());
  f.push(0.40, Vec3(5, 0, 0), Eigen::Quaterniond::Identity());  // back in time
  EXPECT_EQ(f.restarts(), 2u);
  PoseFilterParams bad;
  bad.noise_m = 0.0;
  EXPECT_EQ(bad.validate("link.mocap."),
            "link.mocap.noise_m = 0.000000 is not allowed: must be in (0, 1] m");
}

}  // namespace
}  // namespace flatflight::mocap
