#include "flatflight/flight/flight_config.h"

#include <cmath>
#include <sstream>

#include "flatflight/planning/waypoint_planner.h"

namespace flatflight::flight {

void plan(io::Config& c, const Belief& belief) {
  io::TrajectoryConfig& t = c.trajectory;
  if (t.type != io::TrajectoryConfig::Type::kWaypoints ||
      (!t.allocation && std::isnan(t.corridor_m)))
    return;
  WaypointPlanParams p;
  p.path = t.waypoints;
  p.allocation = t.allocation;
  p.corridor_m = t.corridor_m;
  const WaypointPlan plan = plan_waypoints(p, belief.vehicle);
  if (!t.allocation && t.waypoints.segment_s.empty()) t.times_from_speed = true;
  std::ostringstream note;
  if (t.allocation)
    note << "segment_s chosen by time_allocation=" << to_string(t.allocation->objective)
         << (t.allocation->objective == TimeAllocationParams::Objective::kWeighted
                 ? " (time_weight " + std::to_string(t.allocation->time_weight) + ")"
                 : "");
  const std::size_t added = plan.path.waypoints_ned_m.size() - t.waypoints.waypoints_ned_m.size();
  if (added > 0)
    note << (t.allocation ? "; " : "") << added << " waypoints inserted to meet corridor_m";
  if (!note.str().empty()) t.plan_note = note.str();  // else keep the recorded one
  t.waypoints = plan.path;
  io::resolve_flight_length(c);
}

namespace {
// A parsed configuration planned for the flight the loaders make: a simulated one.
io::Config planned_for_simulation(io::Config c) {
  plan(c, simulated_belief(c));
  return c;
}
}  // namespace

io::Config parse_config(const std::string& text, const std::vector<std::string>& overrides,
                        const io::ConfigDefaults& defaults, const std::string& source) {
  return planned_for_simulation(io::parse_config(text, overrides, defaults, source));
}

io::Config load_config(const std::vector<std::string>& paths,
                       const std::vector<std::string>& overrides,
                       const io::ConfigDefaults& defaults) {
  return planned_for_simulation(io::load_config(paths, overrides, defaults));
}

ConfigTemplate::ConfigTemplate(const std::string& text, const io::ConfigDefaults& defaults,
                               const std::string& source)
    : parsed_(text, defaults, source) {}

io::Config ConfigTemplate::parse(const std::vector<std::string>& overrides) const {
  return planned_for_simulation(parsed_.parse(overrides));
}

io::Config ConfigTemplate::parse_drawn(const std::vector<std::string>& draws,
                                       const std::vector<std::string>& overrides,
                                       io::ConfigTemplate::Refusal refusal) const {
  return planned_for_simulation(parsed_.parse_drawn(draws, overrides, refusal));
}

}  // namespace flatflight::flight
