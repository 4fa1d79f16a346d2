#include "commands.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "flatflight/core/errors.h"
#include "flatflight/core/feasibility.h"
#include "flatflight/core/tracking_controller.h"
#include "flatflight/flight/flight_config.h"
#include "flatflight/flight/flight_setup.h"
#include "flatflight/io/benchmark_suite.h"
#include "flatflight/io/config.h"
#include "flatflight/io/flight_report.h"
#include "flatflight/io/output_file.h"
#include "subprocess.h"

namespace flatflight::app {
namespace {

io::Config load(const CommonOptions& o, HeadingProfile::Mode heading) {
  io::ConfigDefaults d;
  d.heading = heading;
  return flight::load_config(o.config_paths, o.overrides, d);
}

const char* heading_name(const io::Config& c) { return to_string(c.trajectory.heading().mode); }

const char* trajectory_name(const io::TrajectoryConfig& t) {
  switch (t.type) {
    case io::TrajectoryConfig::Type::kFigureEight:
      return "figure eight";
    case io::TrajectoryConfig::Type::kCircle:
      return "circle";
    case io::TrajectoryConfig::Type::kHover:
      return "hover";
    case io::TrajectoryConfig::Type::kWaypoints:
      break;
  }
  return "waypoint path";
}

struct Flight {
  sim::FlightResult result;
  std::string title;
};

Flight fly_once(const io::Config& c) {
  Flight f;
  f.result = flight::fly(c);
  const double end = c.simulation.metrics_end_s;
  f.title = fmt::format(
      "flight: scenario {}, controller {}, heading {}, {:.1f} s (errors from {:.4g} s = "
      "simulation.metrics_start_s{})",
      c.scenario.name, io::to_string(c.controller.type), heading_name(c), c.simulation.duration_s,
      c.simulation.metrics_start_s,
      std::isnan(end) ? std::string(" to the end")
                      : fmt::format(" to {:.4g} s = simulation.metrics_end_s, the path's end; the "
                                    "hover after it apart",
                                    end));
  return f;
}

}  // namespace

int plot(const std::vector<std::string>& args) {
  // The plotting script: $FLATFLIGHT_PLOT_SCRIPT, else the installed copy in
  // BIN/../share/flatflight, else the source tree's (a build tree's program).
  namespace fs = std::filesystem;
  const char* env = std::getenv("FLATFLIGHT_PLOT_SCRIPT");
  std::string script = env ? env : FLATFLIGHT_PLOT_SCRIPT;
  if (!env) {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    const fs::path installed =
        exe.parent_path().parent_path() / "share" / "flatflight" / "flatflight_plot.py";
    if (!ec && fs::exists(installed, ec)) script = installed.string();
  }
  if (!fs::exists(script)) throw Error("--plot: the plotting script '" + script + "' is missing");
  std::cout.flush();
  std::vector<std::string> argv = {FLATFLIGHT_PYTHON, script};
  argv.insert(argv.end(), args.begin(), args.end());
  const int rc = app::run_program(argv);
  if (rc != 0)
    throw Error("--plot: the plotting script failed (exit " + std::to_string(rc) + ": " +
                FLATFLIGHT_PYTHON + " " + script + " " + args.at(0) + " ...)");
  return 0;
}

int run_reference(const CommonOptions& o, const std::optional<std::string>& out_file,
                  const std::optional<std::string>& plot_file) {
  const io::Config c = load(o, HeadingProfile::Mode::kConstant);
  const auto trajectory = io::make_trajectory(c.trajectory);
  const double period = trajectory->period_s();
  const double duration =
      c.reference.duration_s > 0.0 ? c.reference.duration_s : (period > 0.0 ? period : 10.0);
  if (duration * c.reference.rate_hz > io::kMaxReferenceRows)
    throw ConfigError(fmt::format(
        "reference.rate_hz = {} over {} s is not allowed: at most 1e7 rows (lower the rate or "
        "set reference.duration_s)",
        c.reference.rate_hz, duration));
  // The vehicle as the controller believes it: the feed-forward it flies, and the vehicle
  // `check` and `plan` judge the path by.
  const VehicleParams v = c.vehicle.controller_view(c.scenario.mismatch);
  try {
    check_feasible(*trajectory, v, 0.0, duration, 1.0 / c.reference.rate_hz);
  } catch (const InfeasibleTrajectoryError& e) {
    flight::throw_with_fix(e, c.trajectory);
  }
  const std::string csv = io::reference_csv(*trajectory, v, c.reference.rate_hz, duration);
  if (plot_file) {
    // The figure first, from a private copy of the CSV, into a temporary name renamed over
    // the target: a failed plot leaves neither a figure nor the CSV.
    namespace fs = std::filesystem;
    if (fs::path(*plot_file).extension() != ".png")
      throw Error("--plot '" + *plot_file + "': name a .png file");
    const fs::path target(*plot_file);
    const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
    const fs::path tmp_csv = dir / (".flatflight-reference-" + std::to_string(::getpid()) + ".csv");
    const fs::path tmp_png = dir / (".flatflight-reference-" + std::to_string(::getpid()) + ".png");
    io::write_file_atomically(tmp_csv.string(), csv);
    const std::string title =
        fmt::format("the {} (heading {}), vehicle as the controller believes it (scenario {})",
                    trajectory_name(c.trajectory), heading_name(c), c.scenario.name);
    try {
      plot({"reference", tmp_csv.string(), tmp_png.string(), title});
    } catch (...) {
      std::error_code ec;
      fs::remove(tmp_csv, ec);
      fs::remove(tmp_png, ec);
      throw;
    }
    fs::remove(tmp_csv);
    fs::rename(tmp_png, target);
    std::cout << "wrote " << *plot_file << " (the paper's Fig. 4 of the reference)\n";
  }
  if (out_file)
    io::write_file_atomically(*out_file, csv);
  else if (!plot_file)
    std::fwrite(csv.data(), 1, csv.size(), stdout);
  return 0;
}

int run_check(const CommonOptions& o) {
  const io::Config c = load(o, HeadingProfile::Mode::kRotating);
  const auto trajectory = io::make_trajectory(c.trajectory);
  const VehicleParams v = c.vehicle.controller_view(c.scenario.mismatch);
  const FeasibilityReport r =
      feasibility_report(*trajectory, v, 0.0, c.simulation.duration_s,
                         1.0 / c.simulation.control_rate_hz, c.trajectory.limits);
  std::cout << fmt::format(
                   "check: the feed-forward over {:.4g} s at {:.4g} Hz, vehicle as the "
                   "controller believes it (scenario {})\n",
                   c.simulation.duration_s, c.simulation.control_rate_hz, c.scenario.name)
            << r.table();
  if (r.feasible()) return 0;
  if (std::isfinite(r.time_scale)) {
    const std::string fix = io::slower_trajectory(c.trajectory, r.time_scale);
    if (!fix.empty()) std::cout << "  fix: --set '" << fix << "'\n";
  }
  return 1;
}

namespace {
// The marks a course's figures draw beside its samples (course.json of a flight, the first keys
// of plan.json): the waypoints flown, which of them the corridor inserted (the others are the
// gates the user gave), and the corridor.
nlohmann::json course_json(const io::Config& planned, const io::Config& given) {
  nlohmann::json j;
  const auto& flown = planned.trajectory.waypoints.waypoints_ned_m;
  const auto& asked = given.trajectory.waypoints.waypoints_ned_m;
  j["waypoints_ned_m"] = nlohmann::json::array();
  j["inserted"] = nlohmann::json::array();
  for (const Vec3& p : flown) {
    j["waypoints_ned_m"].push_back({p.x(), p.y(), p.z()});
    j["inserted"].push_back(std::find(asked.begin(), asked.end(), p) == asked.end());
  }
  j["corridor_m"] = std::isnan(planned.trajectory.corridor_m)
                        ? nlohmann::json()
                        : nlohmann::json(planned.trajectory.corridor_m);
  return j;
}

// The configuration as given, before flight::load_config plans it (no inserted points).
io::Config load_unplanned(const CommonOptions& o, HeadingProfile::Mode heading) {
  io::ConfigDefaults d;
  d.heading = heading;
  return io::load_config(o.config_paths, o.overrides, d);
}

// plan.json: the course's marks, the vehicle judged and every checked quantity's peak and limit.
nlohmann::json plan_json(const io::Config& c, const io::Config& given, const FeasibilityReport& r) {
  nlohmann::json j = course_json(c, given);
  j["vehicle"] = fmt::format("as the controller believes it (scenario {})", c.scenario.name);
  j["peaks"] = nlohmann::json::array();
  for (const QuantityPeak& q : r.peaks) {
    nlohmann::json k;
    k["quantity"] = q.quantity;
    k["unit"] = q.unit;
    k["key"] = q.key;
    k["peak"] = q.peak;
    k["t_s"] = q.t_s;
    k["floor"] = q.floor;
    k["limit"] = std::isnan(q.limit) ? nlohmann::json() : nlohmann::json(q.limit);
    j["peaks"].push_back(k);
  }
  return j;
}
}  // namespace

int run_plan(const CommonOptions& o, const std::optional<std::string>& out_dir, bool with_plot) {
  const io::Config c = load(o, HeadingProfile::Mode::kConstant);
  if (c.trajectory.type != io::TrajectoryConfig::Type::kWaypoints)
    throw ConfigError(
        "plan: trajectory.type is not allowed here: plan needs "
        "trajectory.type=waypoints");
  if (with_plot && !out_dir) throw ConfigError("plan --plot: give --out DIR for the figures");
  std::optional<io::RunDirectory> out;
  if (out_dir) out.emplace(*out_dir);  // refuses a directory it may not replace, first
  const MinSnapTrajectory traj(c.trajectory.waypoints);
  const VehicleParams v = c.vehicle.controller_view(c.scenario.mismatch);
  const double dt = 1.0 / c.reference.rate_hz;
  const FeasibilityReport r =
      feasibility_report(traj, v, 0.0, traj.period_s(), std::min(dt, 0.01), c.trajectory.limits);
  const auto& w = c.trajectory.waypoints;
  std::cout << fmt::format(
      "plan: {} waypoints, {} segments (holds included), {:.4g} s, snap "
      "cost {:.6g} m^2/s^7; vehicle as the controller believes it (scenario {})\n",
      w.waypoints_ned_m.size(), traj.segment_s().size(), traj.period_s(), traj.snap_cost(),
      c.scenario.name);
  if (!c.trajectory.plan_note.empty()) std::cout << "  " << c.trajectory.plan_note << "\n";
  std::cout << "  segment_s: [";
  for (std::size_t i = 0; i < w.segment_s.size(); ++i)
    std::cout << (i ? ", " : "") << fmt::format("{:.4g}", w.segment_s[i]);
  if (w.segment_s.empty()) std::cout << "from speed_mps " << w.speed_mps;
  std::cout << "]\n" << r.table();
  if (out) {
    out->write("pieces.csv", io::pieces_csv(traj));
    out->write("profile.csv", io::profile_csv(traj, c.reference.rate_hz));
    out->write("plan.csv", io::plan_samples_csv(traj, v, std::max(c.reference.rate_hz, 100.0)));
    const io::Config given = load_unplanned(o, HeadingProfile::Mode::kConstant);
    out->write("plan.json", plan_json(c, given, r).dump(2) + "\n");
    out->write("config.yaml", io::dump_config(c));
    if (with_plot) plot({"plan", out->staging()});
    out->commit();
    std::cout << "wrote " << out->target() << "/pieces.csv, profile.csv, plan.csv, plan.json, "
              << "config.yaml" << (with_plot ? " and figures" : "") << "\n";
  }
  return r.feasible() ? 0 : 1;
}

int run_gains(const CommonOptions& o, bool json) {
  const io::Config c = load(o, HeadingProfile::Mode::kRotating);
  const LqrResult r = design_tracking_lqr(c.controller.lqr);
  if (json)
    std::cout << io::gains_json(r).dump(2) << "\n";
  else
    std::cout << io::gains_text(r);
  return 0;
}

int run_config(const CommonOptions& o, bool reference) {
  if (reference) {
    std::cout << io::config_reference_markdown();
    return 0;
  }
  std::cout << io::dump_config(load(o, HeadingProfile::Mode::kRotating));
  return 0;
}

int run_fly(const CommonOptions& o, const std::string& out_dir, const FlyOutputs& extra) {
  const bool with_plot = extra.plot;
  const io::Config c = load(o, HeadingProfile::Mode::kRotating);
  io::RunDirectory out(out_dir);  // refuses a directory it may not replace before flying
  const Flight f = fly_once(c);
  out.write("log.csv", io::flight_log_csv(f.result.log));
  const auto j =
      io::summary_json(f.result.summary, c.scenario.name, io::to_string(c.controller.type),
                       heading_name(c), f.result.diverged, f.result.message);
  out.write("summary.json", j.dump(2) + "\n");
  out.write("config.yaml", io::dump_config(c));
  const bool course = c.trajectory.type == io::TrajectoryConfig::Type::kWaypoints;
  if (course)
    out.write("course.json",
              course_json(c, load_unplanned(o, HeadingProfile::Mode::kRotating)).dump(2) + "\n");
  // A diverged flight's too (up to the divergence).
  if (with_plot) plot({"fly", out.staging()});
  if (extra.report) plot({"report", out.staging()});
  if (extra.animate) plot({"animate", out.staging()});
  out.commit();
  std::cout << io::summary_table(f.result.summary, f.title);
  std::cout << "wrote " << out_dir << "/log.csv, summary.json, config.yaml"
            << (course ? ", course.json" : "") << (with_plot ? ", figures" : "")
            << (extra.report ? ", report.html" : "") << (extra.animate ? ", flight.mp4" : "")
            << "\n";
  if (f.result.diverged) {
    std::cerr << "flatflight fly: " << f.result.message << " (log written up to that time)\n";
    return kExitDiverged;
  }
  return 0;
}

int run_compare(const CommonOptions& o, const std::string& out_dir, bool with_plot) {
  const io::Config base = load(o, HeadingProfile::Mode::kRotating);
  nlohmann::json rows = nlohmann::json::array();
  std::string csv =
      "controller,rms_north_m,rms_east_m,rms_down_m,rms_3d_m,max_3d_m,rms_heading_rad,"
      "saturated_fraction,diverged\n";
  std::string table = fmt::format(
      "compare: scenario {}, heading {}, {:.1f} s (errors from {:.1f} s)\n", base.scenario.name,
      heading_name(base), base.simulation.duration_s, base.simulation.metrics_start_s);
  table += fmt::format("  {:<12}{:>10}{:>10}{:>10}{:>10}{:>10}{:>12}{:>10}{:>9}  {}\n",
                       "controller", "rms N [m]", "rms E [m]", "rms D [m]", "rms 3d", "max 3d",
                       "rms psi", "ratio", "status", "interface flown");
  const char* asked = to_string(base.controller.lqr.output);
  std::vector<std::string> other_interface;
  io::RunDirectory out(out_dir);
  double flatness_rms = 0.0;
  for (const auto type : io::controller_types()) {
    io::Config c = base;
    c.controller.select(type);
    const Flight f = fly_once(c);
    const auto& s = f.result.summary;
    if (type == io::ControllerType::kFlatness) flatness_rms = s.rms_error_m.norm3d;
    const std::string name = io::to_string(type);
    out.write("log_" + name + ".csv", io::flight_log_csv(f.result.log));
    // The interface is what the flight's commands were (a baseline's law gives no body rates).
    const char* flown = f.result.log.empty() ? "-" : to_string(f.result.log.front().command.mode);
    if (std::string(flown) != asked) other_interface.push_back(name);
    rows.push_back(io::summary_json(s, c.scenario.name, name, heading_name(c), f.result.diverged,
                                    f.result.message));
    rows.back()["interface"] = flown;
    csv += fmt::format("{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{}\n", name,
                       s.rms_error_m.north, s.rms_error_m.east, s.rms_error_m.down,
                       s.rms_error_m.norm3d, s.max_abs_error_m.norm3d, s.rms_heading_error_rad,
                       s.saturated_fraction, f.result.diverged ? 1 : 0);
    table += fmt::format(
        "  {:<12}{:>10.4f}{:>10.4f}{:>10.4f}{:>10.4f}{:>10.4f}{:>12.4f}{:>10.2f}{:>9}  {}\n", name,
        s.rms_error_m.north, s.rms_error_m.east, s.rms_error_m.down, s.rms_error_m.norm3d,
        s.max_abs_error_m.norm3d, s.rms_heading_error_rad,
        s.rms_error_m.norm3d / std::max(flatness_rms, 1e-12), f.result.diverged ? "diverged" : "ok",
        flown);
  }
  table += "  (ratio: rms 3d error over the flatness controller's)\n";
  // What each flew with: the user's interface where the law can give it, and the gains.
  if (!other_interface.empty())
    table += fmt::format(
        "  controller.output is {}; {} flew attitude and yaw rate instead: their laws give no body "
        "rates or torque\n",
        asked, fmt::join(other_interface, ", "));
  table += io::controller_gains_text(base.controller, io::controller_types());
  out.write("compare.csv", csv);
  out.write("compare.json", rows.dump(2) + "\n");
  if (with_plot) plot({"compare", out.staging()});
  out.commit();
  std::cout << table << "wrote " << out_dir << "/compare.csv, compare.json, log_*.csv\n";
  return 0;
}

int run_suite(const CommonOptions& o, const std::string& suite, const std::string& out_dir) {
  const std::vector<io::SuiteFlight> flights = io::benchmark_suite(suite);
  nlohmann::json rows = nlohmann::json::array();
  std::string csv =
      "trajectory,scenario,controller,rms_north_m,rms_east_m,rms_down_m,rms_3d_m,max_3d_m,"
      "rms_heading_rad,max_speed_mps,max_tilt_deg,saturated_fraction,diverged\n";
  std::string table = fmt::format("compare --suite {}: rms and max 3-D error [m]\n", suite);
  io::RunDirectory out(out_dir);
  std::string group;
  for (const io::SuiteFlight& f : flights) {
    std::vector<std::string> overrides = f.overrides;
    overrides.insert(overrides.end(), o.overrides.begin(), o.overrides.end());
    io::ConfigDefaults d;
    d.heading = HeadingProfile::Mode::kRotating;
    const io::Config c = flight::load_config(o.config_paths, overrides, d);
    const sim::FlightResult r = flight::fly(c);
    const auto& s = r.summary;
    const std::string here = f.trajectory + ", scenario " + f.scenario;
    if (here != group) {
      group = here;
      table += fmt::format("  {}\n  {:<28}{:>10}{:>10}{:>10}{:>10}{:>10}\n", here, "controller",
                           "rms 3d", "max 3d", "rms psi", "saturated", "status");
    }
    if (r.diverged)
      table += fmt::format("  {:<28}{:>40}{:>10}\n", f.controller,
                           fmt::format("diverged at {:.2f} s", s.flown_s), "diverged");
    else
      table += fmt::format("  {:<28}{:>10.4f}{:>10.4f}{:>10.4f}{:>10.3f}{:>10}\n", f.controller,
                           s.rms_error_m.norm3d, s.max_abs_error_m.norm3d, s.rms_heading_error_rad,
                           s.saturated_fraction, "ok");
    csv += fmt::format(
        "{},{},{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{}\n",
        f.trajectory, f.scenario, f.controller, s.rms_error_m.north, s.rms_error_m.east,
        s.rms_error_m.down, s.rms_error_m.norm3d, s.max_abs_error_m.norm3d, s.rms_heading_error_rad,
        s.max_speed_mps, s.max_tilt_rad / kDegToRad, s.saturated_fraction, r.diverged ? 1 : 0);
    nlohmann::json j = io::summary_json(s, c.scenario.name, io::to_string(c.controller.type),
                                        heading_name(c), r.diverged, r.message);
    j["trajectory"] = f.trajectory;
    j["label"] = f.controller;
    j["output"] = to_string(c.controller.lqr.output);
    j["overrides"] = f.overrides;
    rows.push_back(j);
  }
  out.write("suite.csv", csv);
  out.write("suite.json", rows.dump(2) + "\n");
  out.commit();
  std::cout << table << "wrote " << out_dir << "/suite.csv, suite.json\n";
  return 0;
}

}  // namespace flatflight::app
