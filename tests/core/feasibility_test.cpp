#include "flatflight/core/feasibility.h"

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
      [&] { check_feasible(f, v, 0.0, 2.0, 0.01); }, "max_thrust_N"));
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

}  // namespace
}  // namespace flatflight
