#include "flatflight/planning/along_path.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "flatflight/planning/min_snap_trajectory.h"

namespace flatflight {
namespace {

constexpr double kPi = std::numbers::pi;

WaypointParams along(std::vector<Vec3> points, std::vector<WaypointConstraint> c = {}) {
  WaypointParams p;
  p.waypoints_ned_m = std::move(points);
  p.constraints = std::move(c);
  p.heading.mode = HeadingProfile::Mode::kAlongPath;
  p.speed_mps = 1.0;
  return p;
}

double wrap(double a) { return std::remainder(a, 2.0 * kPi); }

TEST(AlongPath, FacesTheHorizontalVelocityInNed) {
  // North is psi 0, east +pi/2 (NED, heading about down): flying east faces east.
  const MinSnapTrajectory east(along({Vec3(0, 0, -1), Vec3(0, 3, -1)}));
  EXPECT_NEAR(east.sample(1.5).psi_rad, kPi / 2, 1e-9);
  const MinSnapTrajectory south_west(along({Vec3(0, 0, -1), Vec3(-2, -2, -1)}));
  EXPECT_NEAR(wrap(south_west.sample(1.4).psi_rad), wrap(-3 * kPi / 4), 1e-9);
  // Wherever it moves fast enough the heading is atan2(v_e, v_n), up to whole turns.
  const MinSnapTrajectory box(along({Vec3(0, 0, -1), Vec3(2, 0, -1), Vec3(2, 2, -1),
                                     Vec3(-1, 1, -1), Vec3(0, -2, -1), Vec3(0, 0, -1)}));
  int checked = 0;
  for (double t = 0.0; t < box.period_s(); t += 0.01) {
    const FlatOutput y = box.sample(t);
    if (y.v_ned_mps.head<2>().norm() < 0.1 + 1e-6) continue;
    EXPECT_NEAR(wrap(y.psi_rad - std::atan2(y.v_ned_mps.y(), y.v_ned_mps.x())), 0.0, 1e-9) << t;
    ++checked;
  }
  EXPECT_GT(checked, 500);
}

TEST(AlongPath, IsContinuousAcrossSouthAndItsDerivativesAreExact) {
  // A loop flown counter-clockwise seen from above (north, west, south, east) turns through
  // south: psi must not jump by 2 pi, and rate and acceleration are psi's derivatives.
  const MinSnapTrajectory loop(
      along({Vec3(0, 0, -1), Vec3(2, 0, -1), Vec3(2, -2, -1), Vec3(0, -2, -1), Vec3(0, 0.5, -1)}));
  const double h = 1e-6;
  double previous = loop.sample(0.0).psi_rad;
  for (double t = 0.005; t < loop.period_s(); t += 0.005) {
    const FlatOutput y = loop.sample(t), a = loop.sample(t - h), b = loop.sample(t + h);
    EXPECT_LT(std::abs(y.psi_rad - previous), 0.2) << t;
    previous = y.psi_rad;
    EXPECT_NEAR(y.psi_rate_radps, (b.psi_rad - a.psi_rad) / (2 * h), 1e-4) << t;
    EXPECT_NEAR(y.psi_accel_radps2, (b.psi_rate_radps - a.psi_rate_radps) / (2 * h), 1e-2) << t;
  }
  // It turned left (counter-clockwise: north -> west -> south -> east is -3 pi / 2).
  EXPECT_NEAR(loop.sample(loop.period_s() - 1.0).psi_rad, -1.5 * kPi, 0.3);
}

TEST(AlongPath, SlowPartsTurnTheShorterWayWithinTheirIntervalAndTheEndsRest) {
  // North then east with a 3 s hold at the corner: the heading starts facing north at rest,
  // turns +pi/2 during the slow interval around the hold, and ends at rest facing east.
  std::vector<WaypointConstraint> c(3);
  c[1].hold_s = 3.0;
  const MinSnapTrajectory corner(along({Vec3(0, 0, -1), Vec3(2, 0, -1), Vec3(2, 2, -1)}, c));
  const auto& k = corner.knot_times_s();
  const FlatOutput start = corner.sample(0.0), end = corner.sample(corner.period_s());
  EXPECT_NEAR(start.psi_rad, 0.0, 1e-9);
  EXPECT_NEAR(start.psi_rate_radps, 0.0, 1e-9);
  EXPECT_NEAR(end.psi_rad, kPi / 2, 1e-9);
  EXPECT_NEAR(end.psi_rate_radps, 0.0, 1e-9);
  EXPECT_NEAR(corner.sample(0.5 * (k[1] + k[2])).psi_rad, kPi / 4, 0.05);  // mid-turn mid-hold
  double peak_rate = 0.0;
  for (double t = 0.0; t < corner.period_s(); t += 0.001)
    peak_rate = std::max(peak_rate, std::abs(corner.sample(t).psi_rate_radps));
  EXPECT_LT(peak_rate, 1.0);  // a quarter turn over more than the 3 s hold
  // A path that never reaches min_speed_mps keeps psi0.
  WaypointParams crawl = along({Vec3(0, 0, -1), Vec3(0.1, 0.1, -1)});
  crawl.segment_s = {10.0};
  crawl.heading.psi0_rad = 0.7;
  const MinSnapTrajectory slow(crawl);
  for (double t : {0.0, 5.0, 10.0}) EXPECT_EQ(slow.sample(t).psi_rad, 0.7);
}

TEST(AlongPath, AClimbStraightUpHasNoDirectionAndKeepsItsHeading) {
  const MinSnapTrajectory climb(
      along({Vec3(0, 0, -1), Vec3(1, 0, -1), Vec3(1, 0, -3), Vec3(1, 1, -3)},
            std::vector<WaypointConstraint>(4, WaypointConstraint{true, 0.0, {}, {}})));
  const auto& k = climb.knot_times_s();
  for (double t = k[1]; t <= k[2]; t += 0.1) {
    const FlatOutput y = climb.sample(t);
    EXPECT_TRUE(std::isfinite(y.psi_rad) && std::isfinite(y.psi_rate_radps));
  }
  EXPECT_NEAR(climb.sample(0.5 * (k[0] + k[1])).psi_rad, 0.0, 1e-9);
  EXPECT_NEAR(climb.sample(0.5 * (k[2] + k[3])).psi_rad, kPi / 2, 1e-9);
}

}  // namespace
}  // namespace flatflight
