#pragma once
// Several flights flown on one thread in lockstep: at every physics step the plants of all of
// them advance together, flight i in lane i of one kernel::step over element-wise arrays
// (plant_kernel.h). The lanes share the step's instructions (one SSE2 instruction for two
// flights) and, since one flight's RK4 stages are a chain of dependent operations, hide each
// other's latency: a physics step costs about half as much per flight (README, "Robustness
// campaigns"). Everything else (controllers, attitude loops, mixers, sensors) stays per
// flight, and each flight gets the very numbers Simulator::run gives it, bit for bit
// (tests/sim/lockstep_flights_test.cpp): a lane computes exactly what the scalar step does.

#include <array>
#include <vector>

#include "flatflight/core/position_controller.h"
#include "flatflight/sim/plant_kernel.h"
#include "flatflight/sim/simulator.h"

namespace flatflight::sim {

class LockstepFlights {
 public:
  /// Flights per batch: two measured fastest here (four: 4% slower per flight).
  static constexpr int kLanes = 2;

  /// Adds a flight: a session just made (not yet stepped) and its controller, both outliving
  /// run(). At most kLanes flights.
  void add(FlightSession& session, PositionController& controller);
  int size() const { return static_cast<int>(flights_.size()); }
  /// Flies every flight to its end (as Simulator::run: the controller reset first, then
  /// stepped at each control step); then each session's finish() gives its result.
  void run();

 private:
  using T = kernel::Lanes<kLanes>;
  struct Flight {
    FlightSession* session;
    PositionController* controller;
  };
  void load_lane(int lane, const Flight& f);
  std::vector<Flight> flights_;
  kernel::PlantCoefficients<T> c_;
};

}  // namespace flatflight::sim
