#include "flatflight/io/path_file.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "csv_line.h"
#include "flatflight/core/errors.h"
#include "flatflight/io/input_file.h"

namespace flatflight::io {
namespace {

[[noreturn]] void fail_at_line(const std::string& path, int line, const std::string& what) {
  throw ConfigError(path + ":" + std::to_string(line) + ": " + what);
}

// Comma-separated numbers of one line; nullopt when a field is not a number.
std::optional<std::vector<double>> numbers(const std::string& line) {
  std::vector<double> out;
  for (std::string_view f : csv_fields(line)) {
    const std::optional<double> v = csv_number(f);
    if (!v) return std::nullopt;
    out.push_back(*v);
  }
  return out;
}

// Rows of `lo` to `hi` numbers each (all rows the same width) of a file's text; `path` names it.
std::vector<std::vector<double>> read_rows(const std::string& text, const std::string& path,
                                           std::size_t lo, std::size_t hi, const char* columns,
                                           std::vector<int>& line_of) {
  if (text.size() > kMaxPathFileBytes)
    throw ConfigError(path + ": " + std::to_string(text.size()) +
                      " bytes is not allowed: at most " + std::to_string(kMaxPathFileBytes));
  std::istringstream in(text);
  std::vector<std::vector<double>> rows;
  std::string line;
  int n = 0;
  bool first = true;
  while (std::getline(in, line)) {
    ++n;
    const auto nonblank = line.find_first_not_of(" \t\r");
    if (nonblank == std::string::npos || line[nonblank] == '#') continue;
    auto v = numbers(line);
    if (!v) {
      if (first) {  // a header
        first = false;
        continue;
      }
      fail_at_line(path, n, "'" + line.substr(0, 80) + "' is not " + columns + " (numbers)");
    }
    first = false;
    if (v->size() < lo || v->size() > hi)
      fail_at_line(path, n, std::to_string(v->size()) + " columns is not allowed: need " + columns);
    if (!rows.empty() && v->size() != rows.front().size())
      fail_at_line(path, n,
                   "every row must have as many columns as the first (" +
                       std::to_string(rows.front().size()) + ")");
    for (double x : *v)
      if (!std::isfinite(x)) fail_at_line(path, n, "every value must be finite");
    if (rows.size() == WaypointParams::kMaxWaypoints)
      fail_at_line(
          path, n,
          "more than " + std::to_string(WaypointParams::kMaxWaypoints) + " rows is not allowed");
    rows.push_back(std::move(*v));
    line_of.push_back(n);
  }
  if (rows.size() < 2)
    throw ConfigError(path + ": " + std::to_string(rows.size()) +
                      " rows is not allowed: need at least 2");
  return rows;
}

}  // namespace

std::vector<PathRow> read_waypoints_csv(const std::string& path) {
  return parse_waypoints_csv(read_input_file(path, "path file", kMaxPathFileBytes), path);
}

std::vector<PathRow> read_samples_csv(const std::string& path) {
  return parse_samples_csv(read_input_file(path, "path file", kMaxPathFileBytes), path);
}

std::vector<PathRow> parse_waypoints_csv(const std::string& text, const std::string& path) {
  std::vector<int> lines;
  const auto rows = read_rows(text, path, 3, 4, "pn_m, pe_m, pd_m [, psi_rad]", lines);
  std::vector<PathRow> out;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    PathRow r;
    r.p_ned_m = Vec3(rows[i][0], rows[i][1], rows[i][2]);
    if (rows[i].size() == 4) r.psi_rad = rows[i][3];
    r.line = lines[i];
    out.push_back(r);
  }
  return out;
}

std::vector<PathRow> parse_samples_csv(const std::string& text, const std::string& path) {
  std::vector<int> lines;
  const auto rows = read_rows(text, path, 5, 5, "t_s, pn_m, pe_m, pd_m, psi_rad", lines);
  std::vector<PathRow> out;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    PathRow r;
    r.t_s = rows[i][0];
    r.p_ned_m = Vec3(rows[i][1], rows[i][2], rows[i][3]);
    r.psi_rad = rows[i][4];
    r.line = lines[i];
    if (i > 0 && !(r.t_s > out.back().t_s))
      fail_at_line(path, r.line,
                   "t_s = " + std::to_string(r.t_s) +
                       " is not allowed: times must increase (the row before has " +
                       std::to_string(out.back().t_s) + ")");
    out.push_back(r);
  }
  return out;
}

WaypointParams samples_path(const std::vector<PathRow>& rows, const std::string& path) {
  WaypointParams p;
  p.waypoints_ned_m.clear();
  p.heading.mode = HeadingProfile::Mode::kWaypoints;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const PathRow& r = rows[i];
    if (!p.waypoints_ned_m.empty() && r.p_ned_m == p.waypoints_ned_m.back()) {
      // Still at the point: the time there becomes its hold (the heading stays the first one).
      p.constraints.back().hold_s += r.t_s - rows[i - 1].t_s;
      continue;
    }
    if (i > 0) {
      // A hold ends where the next sample leaves; the segment starts at the last sample there.
      p.segment_s.push_back(r.t_s - rows[i - 1].t_s);
    }
    p.waypoints_ned_m.push_back(r.p_ned_m);
    WaypointConstraint c;
    c.psi_rad = r.psi_rad;
    p.constraints.push_back(c);
  }
  if (p.waypoints_ned_m.size() < 2)
    throw ConfigError(path + ": every sample is at one point: use trajectory.type=hover");
  // A hold at the last point adds nothing (the path rests there anyway); the solver needs
  // durations that are positive.
  if (p.constraints.back().hold_s > 0.0) p.constraints.back().hold_s = 0.0;
  return p;
}

}  // namespace flatflight::io
