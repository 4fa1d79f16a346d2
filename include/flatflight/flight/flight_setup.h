#pragma once
// Assembly of a flight from a configuration: the controller as it believes the vehicle to be,
// the simulated session started on the trajectory, and the one flight that `flatflight fly`,
// the Python module, campaigns and the tests make.

#include <functional>
#include <memory>

#include "flatflight/core/controller_registry.h"
#include "flatflight/core/feasibility.h"
#include "flatflight/core/position_controller.h"
#include "flatflight/core/tracking_controller.h"
#include "flatflight/flight/belief.h"
#include "flatflight/io/config.h"
#include "flatflight/sim/simulator.h"

namespace flatflight::flight {

/// The configured controller (its registry row, core/controller_registry.h) for the trajectory
/// (which must outlive it), believing `belief`, wrapped in the latency prediction when
/// controller.latency_compensation_s > 0; an LQR design through `lqr` when given.
std::unique_ptr<PositionController> make_controller(const io::Config& c, const Belief& belief,
                                                    const Trajectory& trajectory,
                                                    TrackingLqrCache* lqr = nullptr);
/// The same for a simulated flight: make_controller(c, simulated_belief(c), ...).
std::unique_ptr<PositionController> make_controller(const io::Config& c,
                                                    const Trajectory& trajectory,
                                                    TrackingLqrCache* lqr = nullptr);

/// Rethrows e with io::slower_trajectory's fix appended.
[[noreturn]] void throw_with_fix(const InfeasibleTrajectoryError& e, const io::TrajectoryConfig& c);

/// The configured flight made ready to be stepped (what fly flies): the trajectory, the
/// controller tracking it, and the session started on it (the feasibility check passed; an
/// infeasible trajectory's error names the fix in the configuration's own keys). A caller
/// steps the session itself (sim::fly_session, or sim::LockstepFlights beside others).
struct StartedFlight {
  std::unique_ptr<Trajectory> trajectory;
  std::unique_ptr<PositionController> controller;
  std::unique_ptr<sim::FlightSession> session;
};
/// What a thread starting many flights keeps from one to the next (a campaign's threads): the
/// pre-flight check's report and the LQR design. Each is given again only for inputs equal bit
/// for bit, so passing them never changes a flight.
struct FlightCaches {
  FeasibilityCache feasibility;
  TrackingLqrCache lqr;
};
/// `caches`: kept by the caller across flights, or none. `c` must be planned (flight_config.h).
StartedFlight start_flight(const io::Config& c, const std::function<void()>& poll = {},
                           FlightCaches* caches = nullptr);

/// `poll` and `keep_log` as in sim::Simulator::run. An infeasible trajectory's error names the
/// fix in the configuration's own keys (io::slower_trajectory).
sim::FlightResult fly(const io::Config& c, const std::function<void()>& poll = {},
                      bool keep_log = true);

/// The same flight along another trajectory (which must outlive the call): a planned one, or
/// any Trajectory. The configuration's own trajectory is not flown; its simulation section
/// (duration, rates, seed) is used as it is. An infeasible trajectory's error names no
/// configuration key to change (the trajectory is not the configuration's).
sim::FlightResult fly(const io::Config& c, const Trajectory& trajectory,
                      const std::function<void()>& poll = {});

}  // namespace flatflight::flight
