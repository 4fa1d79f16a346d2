#include "flatflight/planning/time_allocation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "flatflight/core/errors.h"
#include "support/matchers.h"

namespace flatflight {
namespace {

WaypointParams path_of(std::vector<Vec3> points) {
  WaypointParams p;
  p.waypoints_ned_m = std::move(points);
  return p;
}

double total(const std::vector<double>& T) {
  double s = 0.0;
  for (double t : T) s += t;
  return s;
}

TEST(TimeAllocation, OneRestToRestSegmentUnderAnAccelerationLimitIsTheScaledSeptic) {
  // 4 m north with |a| <= 2 m/s^2: the septic's peak acceleration is 7.5107 d / T^2, so
  // T = sqrt(7.5107 d / a) = 3.876 s (and the 0.1% margin); bang-bang (the time-optimal) needs
  // 2 sqrt(d / a) = 2.83 s.
  TimeAllocationParams params;
  params.limits.max_accel_mps2 = 2.0;
  params.check_dt_s = 0.001;
  const TimeAllocation a =
      allocate_times(path_of({Vec3(0, 0, -1), Vec3(4, 0, -1)}), VehicleParams{}, params);
  ASSERT_EQ(a.segment_s.size(), 1u);
  EXPECT_NEAR(a.segment_s[0], 1.001 * std::sqrt(7.5107 * 4.0 / 2.0), 1e-3);
  const double ratio = a.segment_s[0] / (2.0 * std::sqrt(4.0 / 2.0));
  EXPECT_GT(ratio, 1.36);
  EXPECT_LT(ratio, 1.38);
}

TEST(TimeAllocation, TheFastestPathIsFeasibleEverywhereAndAtALimit) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::vector<Vec3> points;
  for (int i = 0; i < 12; ++i) points.emplace_back(u(rng), u(rng), -2.0 + 0.3 * u(rng));
  TimeAllocationParams params;
  params.limits.max_speed_mps = 4.0;
  const VehicleParams v;
  const TimeAllocation a = allocate_times(path_of(points), v, params);
  WaypointParams flown = path_of(points);
  flown.segment_s = a.segment_s;
  const MinSnapTrajectory traj(flown);
  // Independently, at a 1 ms step (the allocation checked at 10 ms).
  EXPECT_FALSE(find_infeasibility(traj, v, 0.0, traj.period_s(), 1e-3).has_value());
  const FeasibilityReport r =
      feasibility_report(traj, v, 0.0, traj.period_s(), 1e-3, params.limits);
  EXPECT_TRUE(r.feasible()) << r.table();
  // 2% faster breaks a limit: it is as fast as this distribution allows.
  for (double& t : flown.segment_s) t *= 0.98;
  const MinSnapTrajectory faster(flown);
  EXPECT_FALSE(
      feasibility_report(faster, v, 0.0, faster.period_s(), 1e-3, params.limits).feasible());
}

// A velocity fixed at a waypoint does not scale with the times: the path found at the limit on
// a sped-up copy changes shape when slowed, and the rebuilt result must be checked and slowed
// again until it fits (without that check, 3.9 and 3.99 m/s broke the speed or acceleration
// limit by 1-3%), or be refused naming the fixed velocities when slowing does not help.
TEST(TimeAllocation, AFixedVelocityIsCheckedAgainAfterTheScale) {
  int refused = 0;
  for (const double through_mps : {1.0, 2.5, 3.5, 3.9, 3.99}) {
    WaypointParams p = path_of({Vec3(0, 0, -1), Vec3(3, 1, -1.5), Vec3(5, -1, -1), Vec3(6, 2, -2)});
    p.constraints.assign(4, WaypointConstraint{});
    p.constraints[0].stop = p.constraints[3].stop = true;
    p.constraints[1].velocity_ned_mps = Vec3(through_mps, 0.0, 0.0);
    p.constraints[2].velocity_ned_mps = Vec3(0.0, through_mps, 0.0);
    TimeAllocationParams params;
    params.limits.max_speed_mps = 4.0;
    params.limits.max_accel_mps2 = 6.0;
    const VehicleParams v;
    try {
      const TimeAllocation a = allocate_times(p, v, params);
      p.segment_s = a.segment_s;
    } catch (const InfeasibleTrajectoryError& e) {
      EXPECT_GE(through_mps, 3.9) << e.what();
      EXPECT_NE(std::string(e.what()).find("fixed velocities (velocity_ned_mps)"),
                std::string::npos);
      ++refused;
      continue;
    }
    const MinSnapTrajectory traj(p);
    const FeasibilityReport r =
        feasibility_report(traj, v, 0.0, traj.period_s(), 1e-3, params.limits);
    EXPECT_TRUE(r.feasible()) << through_mps << "\n" << r.table();
  }
  EXPECT_LE(refused, 1);
}

TEST(TimeAllocation, TheDistributionMinimisesSnapForItsDuration) {
  // Any other distribution of the same total time has more snap (the optimum of step 1).
  const std::vector<Vec3> points = {Vec3(0, 0, -1), Vec3(3, 0, -1), Vec3(3, 0.5, -1),
                                    Vec3(0, 2, -1.5), Vec3(1, 3, -1)};
  TimeAllocationParams params;
  const TimeAllocation a = allocate_times(path_of(points), VehicleParams{}, params);
  const double best = a.snap_cost;
  std::mt19937_64 rng(2);
  std::normal_distribution<double> n(0.0, 0.05);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> T = a.segment_s;
    for (double& t : T) t *= std::exp(n(rng));
    const double k = total(a.segment_s) / total(T);
    for (double& t : T) t *= k;
    WaypointParams p = path_of(points);
    p.segment_s = T;
    EXPECT_GT(MinSnapTrajectory(p).snap_cost(), best * (1.0 - 1e-6)) << trial;
  }
}

TEST(TimeAllocation, AWeightTradesSnapForTimeAtTheStationaryPoint) {
  // Step 1's optimum: dJ/dT_i = H_i + rho = 0 for every segment; a larger rho flies faster.
  const std::vector<Vec3> points = {Vec3(0, 0, -1), Vec3(2, 0, -1), Vec3(2, 2, -1), Vec3(0, 2, -1)};
  VehicleParams strong;  // limits far away so that step 2 keeps step 1's times
  strong.max_thrust_N = 1e4;
  strong.max_tilt_rad = 1.5;
  strong.max_yaw_rate_radps = 100.0;
  double previous = 1e9;
  for (double rho : {0.1, 1.0, 10.0}) {
    TimeAllocationParams params;
    params.objective = TimeAllocationParams::Objective::kWeighted;
    params.time_weight = rho;
    const TimeAllocation a = allocate_times(path_of(points), strong, params);
    WaypointParams p = path_of(points);
    p.segment_s = a.segment_s;
    const MinSnapTrajectory traj(p);
    for (double h : traj.snap_cost_gradient()) EXPECT_NEAR(h + rho, 0.0, 1e-3 * rho) << rho;
    EXPECT_LT(a.duration_s, previous);
    previous = a.duration_s;
  }
}

TEST(TimeAllocation, LimitsNoTimingCanMeetAreRefusedWithThePeak) {
  VehicleParams weak;
  weak.max_thrust_N = 10.0;  // hover needs 14.7 N
  const auto p = path_of({Vec3(0, 0, -1), Vec3(1, 0, -1)});
  EXPECT_TRUE(testing::ThrowsWithMessage<InfeasibleTrajectoryError>(
      [&] { allocate_times(p, weak, TimeAllocationParams{}); }, "no slower flight fits"))
      << [&] {
           try {
             allocate_times(p, weak, TimeAllocationParams{});
           } catch (const std::exception& e) {
             return std::string(e.what());
           }
           return std::string();
         }();
  TimeAllocationParams bad;
  bad.limits.max_speed_mps = -1.0;
  EXPECT_TRUE(testing::ThrowsWithMessage<ConfigError>(
      [&] { allocate_times(p, VehicleParams{}, bad); }, "trajectory.max_speed_mps = -1"));
}

}  // namespace
}  // namespace flatflight
