// Belief and truth: a simulated flight's controller believes the scenario's mismatch, a real
// vehicle's the vehicle as described; the planner plans for the belief it is given; parsing
// alone does not plan.

#include "flatflight/flight/belief.h"

#include <gtest/gtest.h>

#include "flatflight/flight/flight_config.h"
#include "flatflight/flight/flight_setup.h"

namespace flatflight::flight {
namespace {

TEST(Belief, ARealVehicleIsBelievedAsDescribedWhateverTheScenario) {
  // Scenario paper: the simulated vehicle is 5% heavier and its rotors 5% weaker than believed.
  const io::Config c = io::parse_config("", {"scenario=paper"});
  const Belief real = real_vehicle_belief(c);
  const Belief simulated = simulated_belief(c);
  EXPECT_EQ(real.vehicle.mass_kg, c.vehicle.body.mass_kg);
  EXPECT_NEAR(simulated.vehicle.mass_kg, c.vehicle.body.mass_kg / 1.05, 1e-12);
  EXPECT_GT(simulated.vehicle.max_thrust_N, real.vehicle.max_thrust_N);  // rotors believed stronger
  // The real belief reads no scenario: the same under any scenario.
  const Belief ideal = real_vehicle_belief(io::parse_config("", {"scenario=ideal"}));
  EXPECT_EQ(ideal.vehicle.mass_kg, real.vehicle.mass_kg);
  EXPECT_EQ(ideal.vehicle.max_thrust_N, real.vehicle.max_thrust_N);
}

TEST(Belief, TheControllerForARealVehicleHoversOnTheDescribedWeight) {
  const io::Config c = io::parse_config("", {"scenario=paper", "trajectory.type=hover"});
  const auto t = io::make_trajectory(c.trajectory);
  const ControlState at_rest = (ControlState() << 0, 0, -1, 0, 0, 0, 0).finished();
  const auto real = make_controller(c, real_vehicle_belief(c), *t);
  const auto simulated = make_controller(c, *t);
  const double weight_N = c.vehicle.body.mass_kg * c.vehicle.body.gravity_mps2;
  EXPECT_NEAR(real->step(0.0, at_rest).command.thrust_N, weight_N, 1e-9);
  EXPECT_NEAR(simulated->step(0.0, at_rest).command.thrust_N, weight_N / 1.05, 1e-9);
}

TEST(Planning, ParsingDoesNotPlanAndPlanningUsesTheBeliefItIsGiven) {
  const std::vector<std::string> o = {
      "trajectory.type=waypoints", "trajectory.waypoints_ned_m=[[0,0,-1],[3,0,-1],[3,3,-1]]",
      "trajectory.time_allocation=fastest", "vehicle.max_tilt_deg=20"};
  io::Config parsed = io::parse_config("", o);
  EXPECT_TRUE(parsed.trajectory.plan_note.empty());
  io::Config light = parsed, heavy = parsed;
  plan(light, real_vehicle_belief(parsed));
  Belief heavier = real_vehicle_belief(parsed);
  heavier.vehicle.mass_kg *= 1.5;  // the same rotors lifting more: less thrust to spare
  heavier.vehicle.max_tilt_rad = 10.0 * kDegToRad;
  plan(heavy, heavier);
  EXPECT_FALSE(light.trajectory.plan_note.empty());
  double light_s = 0.0, heavy_s = 0.0;
  for (double s : light.trajectory.waypoints.segment_s) light_s += s;
  for (double s : heavy.trajectory.waypoints.segment_s) heavy_s += s;
  EXPECT_GT(heavy_s, light_s * 1.1);
  // The default flight length follows the planned path: the path and 5 s at its end.
  EXPECT_NEAR(light.simulation.duration_s, light_s + 5.0, 1e-9);
  EXPECT_NEAR(heavy.simulation.duration_s, heavy_s + 5.0, 1e-9);
  // The simulated loader plans for the simulated belief.
  const io::Config loaded = parse_config("", o);
  io::Config by_hand = parsed;
  plan(by_hand, simulated_belief(parsed));
  EXPECT_EQ(io::dump_config(loaded), io::dump_config(by_hand));
}

}  // namespace
}  // namespace flatflight::flight
