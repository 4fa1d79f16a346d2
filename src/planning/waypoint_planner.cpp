#include "flatflight/planning/waypoint_planner.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "flatflight/core/cancellation.h"
#include "flatflight/core/errors.h"

namespace flatflight {
namespace {

constexpr int kMaxRounds = 12;

double distance_to_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + s * ab)).norm();
}

struct Excursion {
  std::size_t segment = 0;  ///< waypoint segment of the planned path
  double t_s = 0.0, distance_m = 0.0;
};

// The largest distance of each waypoint segment's samples from its straight segment.
std::vector<Excursion> excursions(const MinSnapTrajectory& traj, double dt) {
  const auto& kw = traj.knot_waypoint();
  const auto& knots = traj.knot_times_s();
  const auto& w = traj.params().waypoints_ned_m;
  std::vector<Excursion> out;
  for (std::size_t s = 0; s + 1 < kw.size(); ++s) {
    if (kw[s] == kw[s + 1]) continue;  // a hold
    Excursion e{kw[s], knots[s], 0.0};
    const double T = knots[s + 1] - knots[s];
    const int n = std::max(20, static_cast<int>(std::ceil(T / dt)));
    for (int j = 1; j < n; ++j) {
      const double t = knots[s] + T * j / n;
      const double d = distance_to_segment(traj.position_ned_m(t), w[kw[s]], w[kw[s + 1]]);
      if (d > e.distance_m) e.distance_m = d, e.t_s = t;
    }
    out.push_back(e);
  }
  return out;
}

}  // namespace

WaypointPlan plan_waypoints(const WaypointPlanParams& params, const VehicleParams& vehicle) {
  const double corridor = params.corridor_m;
  if (!std::isnan(corridor) && !(corridor > 0.0 && corridor < 1e6))
    throw ConfigError("trajectory.corridor_m = " + std::to_string(corridor) +
                      " is not allowed: must be in (0, 1e6) m, or absent for no corridor");
  if (auto m = params.path.validate(params.allocation.has_value()); !m.empty())
    throw ConfigError("waypoints: " + m);
  WaypointPlan plan;
  plan.path = params.path;
  const std::size_t n = plan.path.waypoints_ned_m.size();
  for (std::size_t i = 0; i < n; ++i) plan.source.push_back(i);
  plan.inserted.assign(n, false);
  // Segment times as given, when not allocated (speed_mps becomes explicit times so that
  // splitting a segment keeps its duration).
  if (!params.allocation && plan.path.segment_s.empty()) {
    const auto& w = plan.path.waypoints_ned_m;
    for (std::size_t i = 0; i + 1 < n; ++i)
      plan.path.segment_s.push_back((w[i + 1] - w[i]).norm() / plan.path.speed_mps);
  }
  for (;; ++plan.rounds) {
    throw_if_cancelled();
    if (params.allocation) {
      plan.allocation = allocate_times(plan.path, vehicle, *params.allocation);
      plan.path.segment_s = plan.allocation->segment_s;
    }
    const MinSnapTrajectory traj(plan.path);
    const double dt = params.check_dt_s;
    const auto ex = excursions(traj, dt);
    plan.max_corridor_distance_m = 0.0;
    for (const auto& e : ex)
      plan.max_corridor_distance_m = std::max(plan.max_corridor_distance_m, e.distance_m);
    if (std::isnan(corridor)) return plan;
    std::vector<std::size_t> outside;
    for (const auto& e : ex)
      if (e.distance_m > corridor) outside.push_back(e.segment);
    if (outside.empty()) return plan;
    if (plan.rounds == kMaxRounds) {
      const auto worst = *std::max_element(ex.begin(), ex.end(), [](const auto& a, const auto& b) {
        return a.distance_m < b.distance_m;
      });
      const std::size_t from = plan.source[worst.segment];
      std::ostringstream s;
      s << "trajectory.corridor_m = " << corridor << " m cannot be met: the path between "
        << "waypoints_ned_m[" << from << "] and the next leaves the straight line by "
        << worst.distance_m << " m at t = " << worst.t_s << " s after " << kMaxRounds
        << " rounds of inserted points; widen corridor_m, or stop at (stop: true) the waypoints "
           "around it";
      throw ConfigError(s.str());
    }
    // Insert the midpoints, last first so that the indices stay valid.
    WaypointParams& p = plan.path;
    for (auto it = outside.rbegin(); it != outside.rend(); ++it) {
      const std::size_t i = *it;
      const Vec3 mid = 0.5 * (p.waypoints_ned_m[i] + p.waypoints_ned_m[i + 1]);
      p.waypoints_ned_m.insert(p.waypoints_ned_m.begin() + static_cast<long>(i) + 1, mid);
      if (!p.constraints.empty()) {
        WaypointConstraint c;
        const auto& a = p.constraints[i].psi_rad;
        const auto& b = p.constraints[i + 1].psi_rad;
        if (a && b) c.psi_rad = *a + 0.5 * std::remainder(*b - *a, 2.0 * std::numbers::pi);
        p.constraints.insert(p.constraints.begin() + static_cast<long>(i) + 1, c);
      }
      const double half = 0.5 * p.segment_s[i];
      p.segment_s[i] = half;
      p.segment_s.insert(p.segment_s.begin() + static_cast<long>(i) + 1, half);
      plan.source.insert(plan.source.begin() + static_cast<long>(i) + 1, plan.source[i]);
      plan.inserted.insert(plan.inserted.begin() + static_cast<long>(i) + 1, true);
    }
  }
}

}  // namespace flatflight
