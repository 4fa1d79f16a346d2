#pragma once
// Several flights flown on one thread in lockstep: at every physics step the plants of all of
// them advance together, flight i in lane i of one kernel::step over element-wise arrays
// (src/sim/plant_kernel.h, internal). The lanes share the step's instructions (one AVX instruction
// for four flights) and, since one flight's RK4 stages are a chain of dependent operations, hide
// each other's latency (README, "Robustness campaigns"). Everything else (controllers, attitude
// loops, mixers, sensors) stays per flight, and each flight gets the very numbers
// Simulator::run gives it, bit for bit (tests/sim/lockstep_flights_test.cpp): a lane computes
// exactly what the scalar step does.

#include <array>
#include <memory>
#include <vector>

#include "flatflight/core/position_controller.h"
#include "flatflight/sim/simulator.h"

namespace flatflight::sim {

class LockstepFlights {
 public:
  /// Flights per batch. Four with AVX measured fastest here: 13% less time per campaign
  /// flight than two lanes of SSE2; eight (AVX or AVX-512) 4-6% slower than four. Without AVX
  /// four cost what two do.
  static constexpr int kLanes = 4;
  /// Which build of the lanes' step runs: the best the processor has (AVX where it has it), or
  /// the SSE2 one every x86-64 runs. Both give the same numbers (tests).
  enum class Instructions { kBest, kPortable };

  explicit LockstepFlights(Instructions instructions = Instructions::kBest);
  ~LockstepFlights();
  LockstepFlights(const LockstepFlights&) = delete;
  LockstepFlights& operator=(const LockstepFlights&) = delete;

  /// Adds a flight: a session just made (not yet stepped) and its controller, both outliving
  /// run(). At most kLanes flights.
  void add(FlightSession& session, PositionController& controller);
  int size() const { return static_cast<int>(flights_.size()); }
  /// Flies every flight to its end (as Simulator::run: the controller reset first, then
  /// stepped at each control step); then each session's finish() gives its result.
  void run();

 private:
  struct Flight {
    FlightSession* session;
    PositionController* controller;
  };
  void load_lane(int lane, const Flight& f);
  Instructions instructions_;
  std::vector<Flight> flights_;
  struct Coefficients;  // the lanes' kernel::PlantCoefficients
  std::unique_ptr<Coefficients> c_;
};

}  // namespace flatflight::sim
