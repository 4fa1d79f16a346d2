#pragma once
// Paths from files: waypoints (CSV: pn_m, pe_m, pd_m and optionally psi_rad per row) and sampled
// trajectories from other planners (CSV: t_s, pn_m, pe_m, pd_m, psi_rad per row). A first line
// that is not numbers is a header; blank lines and lines starting with '#' are skipped. An
// error names the file, the line and what is wrong (flatflight::ConfigError).

#include <optional>
#include <string>
#include <vector>

#include "flatflight/planning/min_snap_trajectory.h"

namespace flatflight::io {

/// Largest path file read [bytes]: 100,001 rows of 17-digit numbers fit.
constexpr std::size_t kMaxPathFileBytes = 64u << 20;
/// Largest YAML waypoint file read [bytes]: 4 MiB holds 100,001 waypoints as [n, e, d] rows.
constexpr std::size_t kMaxWaypointYamlBytes = 4u << 20;

struct PathRow {
  double t_s = 0.0;  ///< samples only
  Vec3 p_ned_m = Vec3::Zero();
  std::optional<double> psi_rad;
  int line = 0;  ///< 1-based line in the file
};

/// Rows of pn_m, pe_m, pd_m[, psi_rad] (every row the same width).
std::vector<PathRow> read_waypoints_csv(const std::string& path);
/// Rows of t_s, pn_m, pe_m, pd_m, psi_rad with t strictly increasing.
std::vector<PathRow> read_samples_csv(const std::string& path);
/// The same from a file's text (at most kMaxPathFileBytes); `path` names it in errors.
std::vector<PathRow> parse_waypoints_csv(const std::string& text, const std::string& path);
std::vector<PathRow> parse_samples_csv(const std::string& text, const std::string& path);
/// A YAML waypoint file's text (a list of waypoints, or a map whose waypoints_ned_m is one, as
/// trajectory.waypoints_ned_m takes them) into w's waypoints and constraints; `path` names it.
void parse_waypoints_yaml(const std::string& text, const std::string& path, WaypointParams& w);

/// The path through the samples: one waypoint per sample, segment times from the sample times
/// (the first sample at t = 0), the heading per sample (heading mode kWaypoints); consecutive
/// samples at one point become a hold there. The minimum-snap pieces through them are C6, with
/// every derivative up to snap, at rest at the first and last sample.
WaypointParams samples_path(const std::vector<PathRow>& rows, const std::string& path);

}  // namespace flatflight::io
