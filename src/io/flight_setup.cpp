// Assembly of a flight from a configuration: the trajectory, the controller as it believes the
// vehicle to be, and the session started on them.

#include <cmath>

#include "flatflight/core/latency_compensation.h"
#include "flatflight/io/config.h"

namespace flatflight::io {

std::unique_ptr<Trajectory> make_trajectory(const TrajectoryConfig& c) {
  switch (c.type) {
    case TrajectoryConfig::Type::kCircle:
      return std::make_unique<Circle>(c.circle);
    case TrajectoryConfig::Type::kHover:
      return std::make_unique<Hover>(c.hover);
    case TrajectoryConfig::Type::kWaypoints:
      return std::make_unique<MinSnapTrajectory>(c.waypoints);
    case TrajectoryConfig::Type::kFigureEight:
      break;
  }
  return std::make_unique<FigureEight>(c.figure_eight);
}

namespace {
std::unique_ptr<PositionController> make_bare_controller(const Config& c, const Trajectory& t,
                                                         TrackingLqrCache* lqr) {
  const VehicleParams believed = c.vehicle.controller_view(c.scenario.mismatch);
  return controller_kind(c.controller.type)
      .make(believed, c.controller.lqr, c.controller.pid, t, lqr);
}
}  // namespace

std::unique_ptr<PositionController> make_controller(const Config& c, const Trajectory& t,
                                                    TrackingLqrCache* lqr) {
  auto bare = make_bare_controller(c, t, lqr);
  if (c.controller.latency_compensation_s == 0.0) return bare;
  return std::make_unique<LatencyCompensatedController>(
      std::move(bare), t, c.controller.latency_compensation_s, c.vehicle.body.gravity_mps2);
}

StartedFlight start_flight(const Config& c, const std::function<void()>& poll,
                           FlightCaches* caches) {
  StartedFlight f;
  f.trajectory = make_trajectory(c.trajectory);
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

sim::FlightResult fly(const Config& c, const std::function<void()>& poll, bool keep_log) {
  StartedFlight f = start_flight(c, poll);
  f.session->set_logging(keep_log);
  return sim::fly_session(*f.session, *f.controller);
}

sim::FlightResult fly(const Config& c, const Trajectory& trajectory,
                      const std::function<void()>& poll) {
  const auto controller = make_controller(c, trajectory);
  return sim::Simulator(c.vehicle, c.scenario, c.simulation).run(*controller, trajectory, poll);
}

double default_duration_s(const Trajectory& trajectory) {
  const double period = trajectory.period_s();
  if (dynamic_cast<const MinSnapTrajectory*>(&trajectory)) return period + 5.0;
  return period > 0.0 ? 2.0 * period : 30.0;
}

void throw_with_fix(const InfeasibleTrajectoryError& e, const TrajectoryConfig& c) {
  const double k = e.time_scale();
  const std::string fix = std::isfinite(k) && k > 1.0 ? slower_trajectory(c, k) : "";
  if (fix.empty()) throw e;
  throw InfeasibleTrajectoryError(std::string(e.what()) + " (" + fix +
                                      ", or larger limits; simulation.force=true flies it anyway)",
                                  k);
}

}  // namespace flatflight::io
