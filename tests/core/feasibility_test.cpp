#include "flatflight/core/feasibility.h"

#include <cmath>

#include "flatflight/core/errors.h"
#include "flatflight/core/trajectories.h"
#include "support/matchers.h"

namespace flatflight {
namespace {

TEST(Feasibility, PaperFigureEightIsFeasible) {
  const FigureEight f{FigureEightParams{}};
  EXPECT_FALSE(find_infeasibility(f, VehicleParams{}, 0.0, 30.0, 0.01).has_value());
}

TEST(Feasibility, TooFastALapNeedsMoreThrustThanTheVehicleHas) {
  FigureEightParams p;
  p.alpha_m = p.beta_m = 0.0;
  p.lap_s = 2.0;
  p.gamma_m = -1.0;  // a hard vertical bob: climbing at up to 39 m/s^2 needs over 70 N
  const FigureEight f(p);
  const VehicleParams v;
  const auto bad = find_infeasibility(f, v, 0.0, 2.0, 0.01);
  ASSERT_TRUE(bad.has_value());
  EXPECT_EQ(bad->limit, "max_thrust_N");
  EXPECT_GT(bad->value, v.max_thrust_N);
  EXPECT_NE(bad->message().find("t = "), std::string::npos);
  EXPECT_TRUE(testing::ThrowsWithMessage<InfeasibleTrajectoryError>(
      [&] { check_feasible(f, v, 0.0, 2.0, 0.01); }, "beyond vehicle.max_speed_radps = 42 N"));
}

TEST(Feasibility, TiltLimit) {
  FigureEightParams p;
  p.lap_s = 4.0;
  const auto bad = find_infeasibility(FigureEight(p), VehicleParams{}, 0.0, 4.0, 0.01);
  ASSERT_TRUE(bad.has_value());
  EXPECT_EQ(bad->limit, "max_tilt_rad");
}

TEST(Feasibility, FreeFallIsNamed) {
  // Vertical bobbing with a down acceleration of g at the crest: gamma w^2 = g.
  FigureEightParams p;
  p.alpha_m = 0.0;
  p.beta_m = 0.0;
  p.lap_s = 4.0;
  const double w = 4 * kPi / p.lap_s;
  p.gamma_m = 9.80665 / (w * w);
  const auto bad = find_infeasibility(FigureEight(p), VehicleParams{}, 0.0, 4.0, 0.001);
  ASSERT_TRUE(bad.has_value());
  EXPECT_TRUE(bad->limit == "free fall" || bad->limit == "min_thrust_N") << bad->limit;
  EXPECT_NE(bad->message().find("t = "), std::string::npos);
  VehicleParams no_floor;
  no_floor.min_thrust_N = 0.0;
  const auto ff = find_infeasibility(FigureEight(p), no_floor, 0.0, 4.0, 0.001);
  ASSERT_TRUE(ff.has_value());
  EXPECT_EQ(ff->limit, "free fall");
  EXPECT_NE(ff->message().find("zero thrust"), std::string::npos);
}

TEST(FeasibilityReport, TheCircleTiltFixIsTheAnalyticMinimumPeriod) {
  // A level circle of radius r and period P needs a tilt of atan(r w^2 / g): the shortest
  // period at the tilt limit is 2 pi sqrt(r / (g tan(max_tilt))).
  CircleParams c;
  c.radius_m = 1.0;
  c.period_s = 1.0;
  c.heading.mode = HeadingProfile::Mode::kConstant;
  const VehicleParams v;
  const FeasibilityReport r = feasibility_report(Circle(c), v, 0.0, 1.0, 0.001);
  ASSERT_FALSE(r.feasible());
  const double w = 2 * kPi, g = v.gravity_mps2;
  const auto& tilt = r.peaks[2];
  EXPECT_EQ(tilt.quantity, "tilt");
  EXPECT_EQ(tilt.unit, "deg");
  EXPECT_NEAR(tilt.peak, std::atan(w * w / g) / kDegToRad, 1e-9);
  EXPECT_NEAR(tilt.limit, 35.0, 1e-12);
  EXPECT_FALSE(tilt.within());
  const double p_min = 2 * kPi * std::sqrt(1.0 / (g * std::tan(v.max_tilt_rad)));
  EXPECT_NEAR(r.time_scale, p_min, 1e-6);
  // The fix works, and a hair less does not.
  c.period_s = r.time_scale;
  EXPECT_TRUE(feasibility_report(Circle(c), v, 0.0, c.period_s, 0.001).feasible());
  c.period_s = 0.999 * p_min;
  EXPECT_FALSE(feasibility_report(Circle(c), v, 0.0, c.period_s, 0.001).feasible());
}

TEST(FeasibilityReport, ReportsThePeakNotTheFirstViolationAndAFixThatWorks) {
  // Raising the limit to the first violation's value failed again and again; the peak does
  // not. Lap 4 s breaks the tilt and yaw-rate limits; the report's factor fixes both.
  FigureEightParams p;
  p.lap_s = 4.0;
  p.heading.mode = HeadingProfile::Mode::kRotating;
  const VehicleParams v;
  const FeasibilityReport r = feasibility_report(FigureEight(p), v, 0.0, 8.0, 0.01);
  ASSERT_FALSE(r.feasible());
  VehicleParams raised = v;
  raised.max_tilt_rad = (r.peaks[2].peak + 1e-6) * kDegToRad;
  raised.max_yaw_rate_radps = r.peaks[3].peak + 1e-6;
  EXPECT_TRUE(feasibility_report(FigureEight(p), raised, 0.0, 8.0, 0.01).feasible());
  const double k = r.time_scale;
  EXPECT_GT(k, 1.0);
  // Exact on the sampled instants; a resampled slower lap may meet the peak between them.
  FigureEightParams slower = p;
  slower.lap_s = 4.0 * k * 1.001;
  EXPECT_TRUE(feasibility_report(FigureEight(slower), v, 0.0, 2 * slower.lap_s, 0.01).feasible());
  slower.lap_s = 4.0 * k * 0.99;
  EXPECT_FALSE(feasibility_report(FigureEight(slower), v, 0.0, 2 * slower.lap_s, 0.01).feasible());
  EXPECT_NE(r.summary().find("times slower"), std::string::npos);
  EXPECT_NE(r.summary().find("vehicle.max_tilt_deg = 35 deg"), std::string::npos);
}

TEST(FeasibilityReport, NoSlowerFlightHelpsAVehicleThatCannotHover) {
  VehicleParams v;
  v.mass_kg = 5.0;  // 49 N of weight, 42 N of thrust
  const FeasibilityReport r =
      feasibility_report(FigureEight(FigureEightParams{}), v, 0.0, 1.0, 0.01);
  EXPECT_FALSE(r.feasible());
  EXPECT_TRUE(std::isinf(r.time_scale));
  EXPECT_NE(r.summary().find("no slower flight fits"), std::string::npos);
}

TEST(FeasibilityCache, GivesTheReportOfItsInputsAndReusesItOnlyWhenEveryInputRepeats) {
  // The paper's eight (feasible) and the same eight at a 4 s lap (infeasible: tilt), built as
  // separate objects each time, as a campaign's flights build theirs.
  FigureEightParams fast;
  fast.lap_s = 4.0;
  const VehicleParams v;
  VehicleParams heavy = v;
  heavy.mass_kg *= 1.5;
  FeasibilityCache cache;
  const auto same_as_fresh = [&](const Trajectory& t, const VehicleParams& vehicle, double t1) {
    const FeasibilityReport want = feasibility_report(t, vehicle, 0.0, t1, 0.01);
    const FeasibilityReport& got = cache.report(t, vehicle, 0.0, t1, 0.01);
    EXPECT_EQ(got.table(), want.table());
    EXPECT_EQ(got.feasible(), want.feasible());
    EXPECT_EQ(got.time_scale, want.time_scale);
    return got.feasible();
  };
  EXPECT_TRUE(same_as_fresh(FigureEight(FigureEightParams{}), v, 30.0));
  EXPECT_EQ(cache.reused(), 0u);
  EXPECT_TRUE(same_as_fresh(FigureEight(FigureEightParams{}), v, 30.0));  // a new, equal object
  EXPECT_EQ(cache.reused(), 1u);
  // Another trajectory for the same vehicle and interval: its own (infeasible) report.
  EXPECT_FALSE(same_as_fresh(FigureEight(fast), v, 30.0));
  EXPECT_EQ(cache.reused(), 1u);
  EXPECT_FALSE(same_as_fresh(FigureEight(fast), v, 30.0));
  EXPECT_EQ(cache.reused(), 2u);
  // The same trajectory for a heavier vehicle, over a shorter interval: recomputed each.
  EXPECT_FALSE(same_as_fresh(FigureEight(fast), heavy, 30.0));
  EXPECT_FALSE(same_as_fresh(FigureEight(fast), heavy, 20.0));
  EXPECT_EQ(cache.reused(), 2u);
  // A check longer than it keeps (1500 s at 100 Hz) is computed uncached, and the next short
  // one is not mistaken for the check before it.
  EXPECT_TRUE(same_as_fresh(FigureEight(FigureEightParams{}), v, 1500.0));
  EXPECT_FALSE(same_as_fresh(FigureEight(fast), heavy, 20.0));
  EXPECT_EQ(cache.reused(), 2u);
  // check_feasible through it throws as without it.
  EXPECT_TRUE(testing::ThrowsWithMessage<InfeasibleTrajectoryError>(
      [&] { check_feasible(&cache, FigureEight(fast), v, 0.0, 30.0, 0.01); }, "tilt needs"));
  EXPECT_NO_THROW(check_feasible(&cache, FigureEight(FigureEightParams{}), v, 0.0, 30.0, 0.01));
}

}  // namespace
}  // namespace flatflight
