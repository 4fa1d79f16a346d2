// Flights flown in lockstep (their plants stepped together, one per lane) get exactly the
// numbers each gets flown alone: the lanes' arithmetic is the scalar step's, element-wise.

#include "flatflight/sim/lockstep_flights.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "flatflight/flight/flight_config.h"
#include "flatflight/flight/flight_setup.h"
#include "flatflight/io/config.h"

namespace flatflight::sim {
namespace {

// A configured flight, started, and the same flight flown alone for comparison.
struct Flight {
  io::Config config;
  flight::StartedFlight started;
  explicit Flight(const std::vector<std::string>& overrides)
      : config(flight::parse_config("", overrides)) {}
  FlightResult alone() const { return flight::fly(config); }
};

// The flights flown side by side in one lockstep with the given build of the lanes' step;
// their results. The flights are started afresh, so one list can be flown more than once.
std::vector<FlightResult> fly_in_lockstep(
    std::vector<Flight>& flights,
    LockstepFlights::Instructions instructions = LockstepFlights::Instructions::kBest) {
  LockstepFlights lockstep(instructions);
  for (Flight& f : flights) {
    f.started = flight::start_flight(f.config);
    lockstep.add(*f.started.session, *f.started.controller);
  }
  lockstep.run();
  std::vector<FlightResult> out;
  for (Flight& f : flights) out.push_back(f.started.session->finish());
  return out;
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
  // As many flights as lanes, all different: vehicles with 6, 4 and 8 rotors (the lanes step
  // the most slots of any), scenarios (noise, wind, drag or none), controllers and lengths.
  std::vector<Flight> flights;
  flights.emplace_back(std::vector<std::string>{
      "simulation.seed=3", "environment.wind.enabled=true",
      "environment.wind.mean_ned_mps=[2, -1, 0]", "environment.wind.gust_sigma_mps=0.5"});
  flights.emplace_back(std::vector<std::string>{"vehicle.preset=racer_5in", "scenario=ideal",
                                                "controller.type=se3",
                                                "simulation.duration_s=7.5"});
  flights.emplace_back(std::vector<std::string>{"vehicle.airframe=octo_x", "controller.type=pid",
                                                "simulation.seed=9"});
  flights.emplace_back(std::vector<std::string>{"simulation.seed=4", "simulation.duration_s=12"});
  ASSERT_EQ(static_cast<int>(flights.size()), LockstepFlights::kLanes);  // every lane its own
  for (auto instructions :
       {LockstepFlights::Instructions::kBest, LockstepFlights::Instructions::kPortable}) {
    const std::vector<FlightResult> r = fly_in_lockstep(flights, instructions);
    EXPECT_FALSE(r[0].diverged);
    EXPECT_EQ(r[1].summary.flown_s, 7.5);
    EXPECT_EQ(r[3].summary.flown_s, 12.0);
    for (std::size_t i = 0; i < flights.size(); ++i) {
      SCOPED_TRACE("flight " + std::to_string(i));
      expect_same_flight(r[i], flights[i].alone());
    }
    EXPECT_NE(r[0].summary.rms_error_m.norm3d, r[3].summary.rms_error_m.norm3d);
  }
}

TEST(LockstepFlights, TheRotorAerodynamicsBesideTheLinearGetsWhatEachGetsAlone) {
  // Lanes flying the rotor model (scenario unknown) beside lanes flying the linear one
  // (scenario paper) or none: the step computes the rotor terms for all of them then, and the
  // linear lanes' zero coefficients add exact zeros.
  std::vector<Flight> flights;
  flights.emplace_back(std::vector<std::string>{"vehicle.preset=racer_5in", "scenario=unknown",
                                                "controller.disturbance.enabled=true",
                                                "simulation.duration_s=8"});
  flights.emplace_back(std::vector<std::string>{"simulation.seed=2", "simulation.duration_s=8"});
  flights.emplace_back(std::vector<std::string>{"scenario=ideal", "simulation.duration_s=8"});
  const std::vector<FlightResult> r = fly_in_lockstep(flights);
  for (std::size_t i = 0; i < flights.size(); ++i) {
    SCOPED_TRACE("flight " + std::to_string(i));
    expect_same_flight(r[i], flights[i].alone());
  }
}

TEST(LockstepFlights, AFlightThatDivergesLeavesItsNeighbourUntouched) {
  // small_angle cannot follow the rotating heading and diverges early; the flights beside it
  // fly on to their end with the very numbers they get alone (three flights: one lane spare).
  std::vector<Flight> flights;
  flights.emplace_back(std::vector<std::string>{"controller.type=small_angle"});
  flights.emplace_back(std::vector<std::string>{"simulation.seed=5"});
  flights.emplace_back(std::vector<std::string>{"vehicle.preset=hummingbird", "simulation.seed=6"});
  ASSERT_LT(static_cast<int>(flights.size()), LockstepFlights::kLanes);
  const std::vector<FlightResult> r = fly_in_lockstep(flights);
  ASSERT_TRUE(r[0].diverged);
  EXPECT_LT(r[0].summary.flown_s, 29.0);
  for (std::size_t i = 0; i < flights.size(); ++i) {
    SCOPED_TRACE("flight " + std::to_string(i));
    expect_same_flight(r[i], flights[i].alone());
  }
}

}  // namespace
}  // namespace flatflight::sim
