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

io::Config parse_config(const std::string& text, const std::vector<std::string>& overrides,
                        const io::ConfigDefaults& defaults, const std::string& source) {
  io::Config c = io::parse_config(text, overrides, defaults, source);
  plan(c, simulated_belief(c));
  return c;
}

io::Config load_config(const std::vector<std::string>& paths,
                       const std::vector<std::string>& overrides,
                       const io::ConfigDefaults& defaults) {
  io::Config c = io::load_config(paths, overrides, defaults);
  plan(c, simulated_belief(c));
  return c;
}

ConfigTemplate::ConfigTemplate(const std::string& text, const io::ConfigDefaults& defaults,
                               const std::string& source)
    : parsed_(text, defaults, source) {}

io::Config ConfigTemplate::parse(const std::vector<std::string>& overrides) const {
  io::Config c = parsed_.parse(overrides);
  plan(c, simulated_belief(c));
  return c;
}

}  // namespace flatflight::flight
