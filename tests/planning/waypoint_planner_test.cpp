#include "flatflight/planning/waypoint_planner.h"

#include <gtest/gtest.h>

#include "flatflight/core/errors.h"
#include "support/matchers.h"

namespace flatflight {
namespace {

double distance_to_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double s = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + s * ab)).norm();
}

// Largest distance of the path from the user's polygon, at 1 ms, each sample against the
// segment of the user's waypoints it belongs to.
double worst_distance(const WaypointPlan& plan) {
  const MinSnapTrajectory traj(plan.path);
  const auto& kw = traj.knot_waypoint();
  const auto& k = traj.knot_times_s();
  const auto& user = plan.path.waypoints_ned_m;
  double worst = 0.0;
  for (std::size_t s = 0; s + 1 < kw.size(); ++s) {
    // The user's segment: from the source waypoint to the next user waypoint.
    std::size_t a = kw[s], b = kw[s + 1];
    while (plan.inserted[a]) --a;
    while (b < plan.inserted.size() && plan.inserted[b]) ++b;
    for (double t = k[s]; t <= k[s + 1]; t += 1e-3)
      worst = std::max(worst, distance_to_segment(traj.sample(t).p_ned_m, user[a], user[b]));
  }
  return worst;
}

WaypointPlanParams zigzag() {
  WaypointPlanParams p;
  p.path.waypoints_ned_m = {Vec3(0, 0, -1), Vec3(2, 0, -1), Vec3(2, 2, -1), Vec3(0, 2, -1),
                            Vec3(0, 4, -1)};
  p.path.speed_mps = 1.0;
  return p;
}

TEST(WaypointPlanner, TheCorridorIsMetAtEverySample) {
  WaypointPlanParams p = zigzag();
  const double free_path = worst_distance(plan_waypoints(p, VehicleParams{}));
  EXPECT_GT(free_path, 0.2);  // pass-through corners bow out
  for (double corridor : {0.1, 0.03}) {
    p.corridor_m = corridor;
    const WaypointPlan plan = plan_waypoints(p, VehicleParams{});
    EXPECT_GT(plan.path.waypoints_ned_m.size(), 5u) << corridor;
    EXPECT_LE(worst_distance(plan), corridor) << corridor;
    // The user's waypoints are all still there, in order.
    std::size_t user = 0;
    for (std::size_t i = 0; i < plan.inserted.size(); ++i) {
      if (!plan.inserted[i]) {
        EXPECT_EQ(plan.path.waypoints_ned_m[i], zigzag().path.waypoints_ned_m[user++]);
      }
    }
    EXPECT_EQ(user, 5u);
  }
}

TEST(WaypointPlanner, AnInsertedPointsHeadingIsHalfTheShorterTurnAcrossPi) {
  // Per-waypoint headings 3.0 and -3.0 rad (both about south): the short turn between them is
  // 0.28 rad through +-pi, so a point inserted halfway heads south (+-pi), not north (the
  // average of the numbers, 0).
  WaypointPlanParams p;
  p.path.waypoints_ned_m = {Vec3(0, 0, -1), Vec3(0.5, 4, -1), Vec3(1, 0, -1)};
  p.path.speed_mps = 1.0;
  p.path.heading.mode = HeadingProfile::Mode::kWaypoints;
  p.path.constraints.resize(3);
  p.path.constraints[0].psi_rad = 3.0;
  p.path.constraints[1].psi_rad = -3.0;
  p.path.constraints[2].psi_rad = -2.9;
  p.corridor_m = 0.02;
  const WaypointPlan plan = plan_waypoints(p, VehicleParams{});
  ASSERT_GT(plan.path.waypoints_ned_m.size(), 3u);
  int inserted = 0;
  for (std::size_t i = 0; i < plan.inserted.size(); ++i) {
    if (!plan.inserted[i]) continue;
    ++inserted;
    const double psi = *plan.path.constraints[i].psi_rad;
    EXPECT_LT(std::cos(psi), -0.98) << i << ": " << psi;  // within 11 deg of south
  }
  EXPECT_GT(inserted, 0);
}

TEST(WaypointPlanner, TheCorridorWithTimeAllocationIsMetAndFeasible) {
  WaypointPlanParams p = zigzag();
  p.corridor_m = 0.05;
  p.allocation = TimeAllocationParams{};
  p.allocation->limits.max_speed_mps = 3.0;
  const WaypointPlan plan = plan_waypoints(p, VehicleParams{});
  EXPECT_LE(worst_distance(plan), 0.05);
  const MinSnapTrajectory traj(plan.path);
  EXPECT_TRUE(
      feasibility_report(traj, VehicleParams{}, 0.0, traj.period_s(), 1e-3, p.allocation->limits)
          .feasible());
}

TEST(WaypointPlanner, ACorridorThatCannotBeMetNamesTheSegmentTimeAndDistance) {
  WaypointPlanParams p = zigzag();
  p.corridor_m = 1e-7;
  EXPECT_TRUE(testing::ThrowsWithMessage<ConfigError>(
      [&] { plan_waypoints(p, VehicleParams{}); },
      "trajectory.corridor_m = 1e-07 m cannot be met: the path between waypoints_ned_m["));
  p.corridor_m = -1.0;
  EXPECT_TRUE(testing::ThrowsWithMessage<ConfigError>([&] { plan_waypoints(p, VehicleParams{}); },
                                                      "trajectory.corridor_m = -1"));
}

}  // namespace
}  // namespace flatflight
