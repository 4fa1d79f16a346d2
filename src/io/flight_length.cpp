// The flight's length from the configured trajectory: its construction, its default duration,
// and what simulation.laps, duration_s and metrics_start_s make of it.

#include <limits>

#include "flatflight/io/config.h"
#include "yaml_reader.h"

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

double default_duration_s(const Trajectory& trajectory) {
  const double period = trajectory.period_s();
  if (dynamic_cast<const MinSnapTrajectory*>(&trajectory)) return period + 5.0;
  return period > 0.0 ? 2.0 * period : 30.0;
}

void resolve_metrics_window(Config& c, const Trajectory& trajectory) {
  const FlightLengthGiven& g = c.length_given;
  sim::SimulationParams& p = c.simulation;
  // A planned path is counted whole, from its start on the reference at rest to its end; the
  // hover after it is reported apart. A periodic trajectory from a settling start, shorter if
  // the flight is short, to the end.
  const bool path = dynamic_cast<const MinSnapTrajectory*>(&trajectory) != nullptr;
  const double period = trajectory.period_s();
  p.metrics_start_s = g.metrics_start_s ? *g.metrics_start_s
                      : path            ? 0.0
                                        : std::min(5.0, 0.25 * p.duration_s);
  p.metrics_end_s = g.metrics_end_s ? *g.metrics_end_s
                    : path && period < p.duration_s && period > p.metrics_start_s
                        ? period
                        : std::numeric_limits<double>::quiet_NaN();
}

void resolve_flight_length(Config& c) {
  const FlightLengthGiven& g = c.length_given;
  sim::SimulationParams& p = c.simulation;
  // Times a time allocation has yet to choose: the length is the speed_mps path's until
  // flight::plan resolves it again once planned, and none when that placeholder path is not
  // allowed (a course too long for speed_mps within a segment's 1e5 s: the allocation's own
  // times may be).
  std::unique_ptr<Trajectory> trajectory;
  try {
    trajectory = make_trajectory(c.trajectory);
  } catch (const ConfigError&) {
    if (c.trajectory.type == TrajectoryConfig::Type::kWaypoints && c.trajectory.allocation &&
        c.trajectory.waypoints.segment_s.empty())
      return;
    throw;
  }
  const double period = trajectory->period_s();
  p.duration_s = default_duration_s(*trajectory);
  if (g.laps) {
    if (!(*g.laps > 0.0 && period > 0.0))
      fail("simulation.laps", std::to_string(*g.laps),
           "must be > 0, for a trajectory with a period");
    p.duration_s = *g.laps * period;
    if (p.duration_s > sim::kMaxDuration_s)
      fail("simulation.laps", g.laps_text,
           "laps of " + std::to_string(period) + " s must last at most 1e5 s");
  }
  if (g.duration_s) p.duration_s = *g.duration_s;
  resolve_metrics_window(c, *trajectory);
  // A path longer than a flight may be (a 100,000-waypoint plan) is still a valid trajectory
  // to plan and check: its defaulted duration is refused when it is flown (the simulator
  // validates again), not here.
  const bool defaulted = !g.duration_s && !g.laps;
  const std::string problem = p.validate();
  if (!problem.empty() && !(defaulted && problem.rfind("duration_s", 0) == 0))
    check(problem, "simulation.");
}

}  // namespace flatflight::io
