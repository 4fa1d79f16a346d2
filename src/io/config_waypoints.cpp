// A waypoint list, trajectory.waypoints_ned_m's or a waypoints file's (config_sections.h): each
// entry a point or a map of a point and its constraints.

#include <string>
#include <vector>

#include "config_sections.h"

namespace flatflight::io {

void parse_waypoint_list(const YAML::Node& list, const std::string& list_key, WaypointParams& w) {
  // Each entry: [n, e, d], or {position_ned_m: [n, e, d], stop, hold_s, velocity_ned_mps,
  // psi_rad}.
  if (!list.IsSequence())
    fail(list_key, scalar_text(list),
         std::string("must be a list of [n, e, d] points or {") + kEntryPosition + ", " +
             kEntryStop + ", " + kEntryHold + ", " + kEntryVelocity + ", " + kEntryPsi + "} maps");
  w.waypoints_ned_m.clear();
  w.constraints.clear();
  std::vector<WaypointConstraint> constraints;
  bool any = false;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string key = list_key + "[" + std::to_string(i) + "]";
    Vec3 p = Vec3::Zero();
    WaypointConstraint wc;
    if (list[i].IsMap()) {
      Section e(list[i], key);
      if (!e.has(kEntryPosition))
        fail(key, scalar_text(list[i]), std::string("needs ") + kEntryPosition);
      e.vec3(kEntryPosition, p);
      e.boolean(kEntryStop, wc.stop);
      e.number(kEntryHold, wc.hold_s);
      if (e.has(kEntryVelocity)) {
        Vec3 v;
        e.vec3(kEntryVelocity, v);
        wc.velocity_ned_mps = v;
      }
      if (e.has(kEntryPsi)) {
        double psi = 0.0;
        e.number(kEntryPsi, psi);
        wc.psi_rad = psi;
      }
      e.finish();
      any = true;
    } else {
      if (!list[i].IsSequence() || list[i].size() != 3)
        fail(key, scalar_text(list[i]), "must be a list of 3 numbers");
      for (std::size_t k = 0; k < 3; ++k)
        p(static_cast<int>(k)) = parse_number(list[i][k], key + "[" + std::to_string(k) + "]");
    }
    w.waypoints_ned_m.push_back(p);
    constraints.push_back(wc);
  }
  if (any) w.constraints = constraints;
}

}  // namespace flatflight::io
