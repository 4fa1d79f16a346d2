#include "flatflight/core/min_snap_trajectory.h"

#include <random>

#include "flatflight/core/errors.h"
#include "flatflight/core/feasibility.h"
#include "support/matchers.h"

namespace flatflight {
namespace {
using testing::AllNear;

constexpr double kKnotTol = 1e-9;  // waypoint interpolation and continuity at the knots

WaypointParams random_path(std::uint64_t seed, int points) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-2.0, 2.0), dur(0.8, 3.0);
  WaypointParams p;
  p.waypoints_ned_m.clear();
  for (int i = 0; i < points; ++i)
    p.waypoints_ned_m.emplace_back(u(rng), u(rng), -1.0 + 0.3 * u(rng));
  for (int i = 0; i + 1 < points; ++i) p.segment_s.push_back(dur(rng));
  return p;
}

TEST(MinSnap, TwoPointsGiveTheRestToRestSeptic) {
  // With one segment the optimum is p0 + (p1 - p0)(35 s^4 - 84 s^5 + 70 s^6 - 20 s^7).
  WaypointParams p;
  p.waypoints_ned_m = {Vec3(0, 0, -1), Vec3(2, -1, -2)};
  p.segment_s = {4.0};
  const MinSnapTrajectory traj(p);
  for (double t : {0.3, 1.0, 2.0, 3.7}) {
    const double s = t / 4.0;
    const double shape =
        35 * std::pow(s, 4) - 84 * std::pow(s, 5) + 70 * std::pow(s, 6) - 20 * std::pow(s, 7);
    EXPECT_TRUE(AllNear(
        traj.sample(t).p_ned_m,
        p.waypoints_ned_m[0] + shape * (p.waypoints_ned_m[1] - p.waypoints_ned_m[0]), 1e-12));
  }
}

TEST(MinSnap, PassesThroughWaypointsAtRestAtBothEndsAndSmoothAtKnots) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const WaypointParams p = random_path(seed, 2 + static_cast<int>(seed % 6));
    const MinSnapTrajectory traj(p);
    const auto& knots = traj.knot_times_s();
    for (size_t i = 0; i < knots.size(); ++i)
      EXPECT_TRUE(AllNear(traj.sample(knots[i]).p_ned_m, p.waypoints_ned_m[i], kKnotTol));
    for (double t : {0.0, traj.period_s()}) {
      const FlatOutput y = traj.sample(t);
      EXPECT_TRUE(AllNear(y.v_ned_mps, Vec3::Zero(), kKnotTol));
      EXPECT_TRUE(AllNear(y.a_ned_mps2, Vec3::Zero(), kKnotTol));
      EXPECT_TRUE(AllNear(y.j_ned_mps3, Vec3::Zero(), kKnotTol));
    }
    for (size_t i = 1; i + 1 < knots.size(); ++i) {
      const FlatOutput a = traj.sample(knots[i] - 1e-10), b = traj.sample(knots[i] + 1e-10);
      EXPECT_TRUE(AllNear(a.v_ned_mps, b.v_ned_mps, 1e-7));
      EXPECT_TRUE(AllNear(a.a_ned_mps2, b.a_ned_mps2, 1e-7));
      EXPECT_TRUE(AllNear(a.j_ned_mps3, b.j_ned_mps3, 1e-6));
      EXPECT_TRUE(AllNear(a.s_ned_mps4, b.s_ned_mps4, 1e-5));
    }
  }
}

TEST(MinSnap, DerivativesMatchFiniteDifferences) {
  const MinSnapTrajectory traj(random_path(7, 5));
  const double h = 1e-5;
  for (double t = 0.05; t < traj.period_s(); t += 0.37) {
    const FlatOutput m = traj.sample(t - h), p = traj.sample(t + h), y = traj.sample(t);
    EXPECT_TRUE(AllNear((p.p_ned_m - m.p_ned_m) / (2 * h), y.v_ned_mps, 1e-6));
    EXPECT_TRUE(AllNear((p.v_ned_mps - m.v_ned_mps) / (2 * h), y.a_ned_mps2, 1e-6));
    EXPECT_TRUE(AllNear((p.a_ned_mps2 - m.a_ned_mps2) / (2 * h), y.j_ned_mps3, 1e-5));
    EXPECT_TRUE(AllNear((p.j_ned_mps3 - m.j_ned_mps3) / (2 * h), y.s_ned_mps4, 1e-4));
  }
}

TEST(MinSnap, SnapIsStationaryAgainstEveryAdmissibleVariation) {
  // Any d(t) with d and its first three derivatives zero at every knot keeps the waypoints, the
  // rest at both ends and C3 continuity. On segment i take d = c_i tau^4 (1 - tau)^4. The snap
  // cost is quadratic, J(p + d) = J(p) + 2 <snap(p), snap(d)> + J(d), so p is the minimiser only
  // if the cross term vanishes for every such d; then J(p + d) > J(p).
  const double gx[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                        -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                        0.7966664774136267,  0.9602898564975363};
  const double gw[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                        0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                        0.2223810344533745, 0.1012285362903763};
  std::mt19937_64 rng(17);
  std::normal_distribution<double> nd(0.0, 1.0);
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const MinSnapTrajectory traj(random_path(seed, 5));
    const auto& knots = traj.knot_times_s();
    double cross = 0.0, jd = 0.0;
    for (size_t i = 0; i + 1 < knots.size(); ++i) {
      const Vec3 c(nd(rng), nd(rng), nd(rng));
      const double T = knots[i + 1] - knots[i];
      for (int q = 0; q < 8; ++q) {
        const double tau = 0.5 * (gx[q] + 1.0);
        // Fourth tau-derivative of tau^4 (1 - tau)^4, then to time: / T^4.
        const double d4 = (24 - 480 * tau + 2160 * tau * tau - 3360 * std::pow(tau, 3) +
                           1680 * std::pow(tau, 4)) /
                          std::pow(T, 4);
        const Vec3 snap = traj.sample(knots[i] + tau * T).s_ned_mps4;
        cross += 0.5 * T * gw[q] * snap.dot(c * d4);
        jd += 0.5 * T * gw[q] * (c * d4).squaredNorm();
      }
    }
    EXPECT_LE(std::abs(cross), 1e-8 * std::sqrt(traj.snap_cost() * jd)) << "seed " << seed;
    EXPECT_GT(jd, 0.0);
  }
}

TEST(MinSnap, StretchingTimeByKCutsTheSnapCostByKToTheSeventh) {
  const WaypointParams p = random_path(3, 4);
  const double c1 = MinSnapTrajectory(p).snap_cost();
  WaypointParams slow = p;
  for (double& s : slow.segment_s) s *= 2.0;
  EXPECT_GT(c1, 0.0);
  EXPECT_NEAR(MinSnapTrajectory(slow).snap_cost() / c1, std::pow(2.0, -7), 1e-9);
}

TEST(MinSnap, SpeedSetsTheSegmentTimesAndFeasibilityIsChecked) {
  WaypointParams p;  // the default box
  p.speed_mps = 0.5;
  const MinSnapTrajectory traj(p);
  const double length = 4 * std::sqrt(1.0 + 0.25);
  EXPECT_NEAR(traj.period_s(), length / 0.5, 1e-12);
  EXPECT_FALSE(find_infeasibility(traj, VehicleParams{}, 0.0, traj.period_s(), 0.01).has_value());
  p.speed_mps = 3.0;
  const auto bad = find_infeasibility(MinSnapTrajectory(p), VehicleParams{}, 0.0, 10.0, 0.01);
  ASSERT_TRUE(bad.has_value());
  EXPECT_EQ(bad->limit, "max_tilt_rad");
}

TEST(MinSnap, BadWaypointsAreRejected) {
  WaypointParams p;
  p.waypoints_ned_m = {Vec3(0, 0, -1)};
  EXPECT_TRUE(testing::ThrowsWithMessage<ConfigError>([&] { MinSnapTrajectory{p}; }, "at least 2"));
  p.waypoints_ned_m = {Vec3(0, 0, -1), Vec3(1, 0, -1)};
  p.segment_s = {1.0, 2.0};
  EXPECT_TRUE(
      testing::ThrowsWithMessage<ConfigError>([&] { MinSnapTrajectory{p}; }, "one per segment"));
  p.segment_s = {-1.0};
  EXPECT_TRUE(
      testing::ThrowsWithMessage<ConfigError>([&] { MinSnapTrajectory{p}; }, "segment_s[0]"));
  p.segment_s.clear();
  p.waypoints_ned_m = {Vec3(0, 0, -1), Vec3(0, 0, -1)};
  EXPECT_TRUE(testing::ThrowsWithMessage<ConfigError>([&] { MinSnapTrajectory{p}; }, "repeats"));
  p.waypoints_ned_m = {Vec3(0, 0, -1), Vec3(1, 0, -1)};
  p.heading.mode = HeadingProfile::Mode::kRotating;
  EXPECT_TRUE(testing::ThrowsWithMessage<ConfigError>([&] { MinSnapTrajectory{p}; }, "rotating"));
}

}  // namespace
}  // namespace flatflight
