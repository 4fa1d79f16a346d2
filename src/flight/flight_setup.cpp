// Assembly of a flight from a configuration: the controller as it believes the vehicle to be,
// and the simulated session started on the trajectory.

#include "flatflight/flight/flight_setup.h"

#include <cmath>

#include "flatflight/core/latency_compensation.h"

namespace flatflight::flight {

std::unique_ptr<PositionController> make_controller(const io::Config& c, const Belief& belief,
                                                    const Trajectory& t, TrackingLqrCache* lqr) {
  auto bare = controller_kind(c.controller.type)
                  .make(belief.vehicle, c.controller.lqr, c.controller.pid, t, lqr);
  if (c.controller.latency_compensation_s == 0.0) return bare;
  return std::make_unique<LatencyCompensatedController>(
      std::move(bare), t, c.controller.latency_compensation_s, belief.vehicle.gravity_mps2);
}

std::unique_ptr<PositionController> make_controller(const io::Config& c, const Trajectory& t,
                                                    TrackingLqrCache* lqr) {
  return make_controller(c, simulated_belief(c), t, lqr);
}

StartedFlight start_flight(const io::Config& c, const std::function<void()>& poll,
                           FlightCaches* caches) {
  StartedFlight f;
  f.trajectory = io::make_trajectory(c.trajectory);
  f.controller = make_controller(c, *f.trajectory, caches ? &caches->lqr : nullptr);
  const sim::Simulator simulator(c.vehicle, c.scenario, c.simulation);
  try {
    f.session = std::make_unique<sim::FlightSession>(simulator, *f.trajectory, poll,
                                                     caches ? &caches->feasibility : nullptr);
  } catch (const InfeasibleTrajectoryError& e) {
    throw_with_fix(e, c.trajectory);
  }
  return f;
}

sim::FlightResult fly(const io::Config& c, const std::function<void()>& poll, bool keep_log) {
  StartedFlight f = start_flight(c, poll);
  f.session->set_logging(keep_log);
  return sim::fly_session(*f.session, *f.controller);
}

sim::FlightResult fly(const io::Config& c, const Trajectory& trajectory,
                      const std::function<void()>& poll) {
  const auto controller = make_controller(c, trajectory);
  return sim::Simulator(c.vehicle, c.scenario, c.simulation).run(*controller, trajectory, poll);
}

void throw_with_fix(const InfeasibleTrajectoryError& e, const io::TrajectoryConfig& c) {
  const double k = e.time_scale();
  const std::string fix = std::isfinite(k) && k > 1.0 ? io::slower_trajectory(c, k) : "";
  if (fix.empty()) throw e;
  throw InfeasibleTrajectoryError(std::string(e.what()) + " (" + fix +
                                      ", or larger limits; simulation.force=true flies it anyway)",
                                  k);
}

}  // namespace flatflight::flight
