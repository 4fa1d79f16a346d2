// Flights flown in lockstep (their plants stepped together, one per lane) get exactly the
// numbers each gets flown alone: the lanes' arithmetic is the scalar step's, element-wise.

#include "flatflight/sim/lockstep_flights.h"

#include <gtest/gtest.h>

#include <utility>

#include "flatflight/io/config.h"

namespace flatflight::sim {
namespace {

// A configured flight, started, and the same flight flown alone for comparison.
struct Flight {
  io::Config config;
  io::StartedFlight started;
  explicit Flight(const std::vector<std::string>& overrides)
      : config(io::parse_config("", overrides)), started(io::start_flight(config)) {}
  FlightResult alone() const { return io::fly(config); }
};

// Both flights flown side by side in one lockstep; their results.
std::pair<FlightResult, FlightResult> fly_in_lockstep(Flight& a, Flight& b) {
  LockstepFlights lockstep;
  lockstep.add(*a.started.session, *a.started.controller);
  lockstep.add(*b.started.session, *b.started.controller);
  lockstep.run();
  return {a.started.session->finish(), b.started.session->finish()};
}

void expect_same_flight(const FlightResult& a, const FlightResult& b) {
  ASSERT_EQ(a.log.size(), b.log.size());
  EXPECT_EQ(a.diverged, b.diverged);
  EXPECT_EQ(a.message, b.message);
  for (std::size_t i = 0; i < a.log.size(); ++i) {
    // Exact equality: any difference in the arithmetic would show here.
    ASSERT_EQ(a.log[i].x, b.log[i].x) << "row " << i;
    ASSERT_EQ(a.log[i].attitude.roll_rad, b.log[i].attitude.roll_rad) << "row " << i;
    ASSERT_EQ(a.log[i].omega_b_radps, b.log[i].omega_b_radps) << "row " << i;
    ASSERT_EQ(a.log[i].rotor_speed_radps, b.log[i].rotor_speed_radps) << "row " << i;
    ASSERT_EQ(a.log[i].command.thrust_N, b.log[i].command.thrust_N) << "row " << i;
  }
  EXPECT_EQ(a.summary.rms_error_m.norm3d, b.summary.rms_error_m.norm3d);
  EXPECT_EQ(a.summary.max_abs_error_whole_flight_m.norm3d,
            b.summary.max_abs_error_whole_flight_m.norm3d);
  EXPECT_EQ(a.summary.saturated_fraction, b.summary.saturated_fraction);
  EXPECT_EQ(a.summary.flown_s, b.summary.flown_s);
}

TEST(LockstepFlights, EachFlightGetsWhatItGetsFlownAlone) {
  // Different vehicles (a hexacopter and a quadrotor racer), scenarios (noise, wind, drag or
  // none), controllers and lengths, side by side.
  Flight a({"simulation.seed=3", "environment.wind.enabled=true",
            "environment.wind.mean_ned_mps=[2, -1, 0]", "environment.wind.gust_sigma_mps=0.5"});
  Flight b({"vehicle.preset=racer_5in", "scenario=ideal", "controller.type=se3",
            "simulation.duration_s=7.5"});
  ASSERT_LT(LockstepFlights::kLanes, 3);  // two flights fill the lanes (or more than fill)
  const auto [ra, rb] = fly_in_lockstep(a, b);
  EXPECT_FALSE(ra.diverged);
  EXPECT_EQ(rb.summary.flown_s, 7.5);
  expect_same_flight(ra, a.alone());
  expect_same_flight(rb, b.alone());
  EXPECT_NE(ra.summary.rms_error_m.norm3d, rb.summary.rms_error_m.norm3d);
}

TEST(LockstepFlights, AFlightThatDivergesLeavesItsNeighbourUntouched) {
  // small_angle cannot follow the rotating heading and diverges early; the flight beside it
  // flies on to its end with the very numbers it gets alone.
  Flight bad({"controller.type=small_angle"});
  Flight good({"simulation.seed=5"});
  const auto [rbad, rgood] = fly_in_lockstep(bad, good);
  ASSERT_TRUE(rbad.diverged);
  EXPECT_LT(rbad.summary.flown_s, 29.0);
  expect_same_flight(rbad, bad.alone());
  expect_same_flight(rgood, good.alone());
}

}  // namespace
}  // namespace flatflight::sim
