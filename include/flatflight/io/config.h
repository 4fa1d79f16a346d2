#pragma once
// The YAML configuration: sections vehicle, trajectory, controller, scenario, environment,
// simulation, reference and link. Every value is validated; an unknown key is an error; any value
// can be overridden by "section.key=value" strings (the command line's --set). The keys are listed
// in the README, "Configuration".

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "flatflight/core/controller_params.h"
#include "flatflight/core/controller_registry.h"
#include "flatflight/core/errors.h"
#include "flatflight/core/feasibility.h"
#include "flatflight/core/pid_controller.h"
#include "flatflight/core/position_controller.h"
#include "flatflight/core/tracking_controller.h"
#include "flatflight/core/trajectories.h"
#include "flatflight/offboard/offboard_params.h"
#include "flatflight/planning/min_snap_trajectory.h"
#include "flatflight/planning/waypoint_planner.h"
#include "flatflight/sim/scenario.h"
#include "flatflight/sim/simulator.h"

namespace flatflight::io {

struct TrajectoryConfig {
  enum class Type { kFigureEight, kCircle, kHover, kWaypoints };
  Type type = Type::kFigureEight;
  FigureEightParams figure_eight;
  CircleParams circle;
  HoverParams hover;
  WaypointParams waypoints;
  /// Waypoints: segment times chosen by the planner (trajectory.time_allocation); resolved at
  /// parse time into waypoints.segment_s, so the config records the times flown.
  std::optional<TimeAllocationParams> allocation;
  /// Planner limits beyond the vehicle's (trajectory.max_speed_mps, ...), for the allocation
  /// and `flatflight check`.
  PathLimits limits;
  /// Waypoints: largest distance from the straight polygon [m]; NaN: none. Points inserted to
  /// meet it are part of waypoints after parsing.
  double corridor_m = std::numeric_limits<double>::quiet_NaN();
  /// type=samples: the CSV the path was read from (waypoints then holds its samples).
  std::string samples_file;
  /// What the planner did (trajectory.planned, written by the planner into the configs it
  /// records, so that a replayed config says where its times came from).
  std::string plan_note;
  /// Waypoints: the times come from waypoints.speed_mps although the planner (corridor_m) wrote
  /// them into waypoints.segment_s; a fix then scales speed_mps, the key the user set.
  bool times_from_speed = false;
  const HeadingProfile& heading() const;
};

/// The position controllers and their names: core/controller_registry.h.
using flatflight::ControllerType;
using flatflight::to_string;
/// Every controller type `compare` flies, in its order (the template pd_ff is not flown).
const std::vector<ControllerType>& controller_types();
/// A controller's name (controller_registry.h); nullopt for any other word.
std::optional<ControllerType> parse_controller_type(const std::string& s);

struct ControllerConfig {
  ControllerType type = ControllerType::kFlatness;
  ControllerParams lqr;
  PidParams pid;  ///< gains of pid, pid_ff and se3
  /// Measurement + command latency the controller predicts over (latency_compensation.h) [s];
  /// 0: none. Applies to every controller type. In a configuration, absent or "auto" takes the
  /// scenario's declared motion-capture latency (0 when motion capture is off).
  double latency_compensation_s = 0.0;
  /// lqr.disturbance's bandwidth and thrust lag were left to the vehicle (absent or "auto"):
  /// 0.8 of its attitude-loop bandwidth (at most half the control rate, in rad/s) and its motor
  /// time constant.
  bool disturbance_bandwidth_auto = true;
  /// The LQR weights' bandwidth (ControllerParams::scaled_to_bandwidth): 0 leaves the q_* keys
  /// as listed; auto (weights_bandwidth_auto) derives it from the attitude loop.
  double weights_bandwidth_radps = 0.0;
  bool weights_bandwidth_auto = false;
  /// lqr.thrust_lead_s given as auto: the motor time constant plus half the control period.
  bool thrust_lead_auto = false;
  /// lqr.rates_lead_s given as auto: the motor time constant plus the inverse of the described
  /// attitude loop's rate gain (sim::design_attitude_gains).
  bool rates_lead_auto = false;
  bool disturbance_lag_auto = true;
  /// Sets type and the switches that follow from it (feed-forward, inverse map).
  void select(ControllerType t);
};

/// The overrides with which controller type `t` flies a configuration made for another (a
/// campaign's pass, as `compare` flies it): controller.output=attitude_yaw_rate when its law
/// gives no body rates and the configuration asks them, controller.disturbance.enabled=false
/// when it has no disturbance estimate and the configuration enables one; empty when it flies
/// the configuration as it is.
std::vector<std::string> fallback_overrides(const ControllerConfig& configured, ControllerType t);
/// For a table's foot, lines indented by two spaces: the command interface each controller of
/// `types` sends (controller.output, or attitude and yaw rate where its law gives no body
/// rates), and whether it flies without the configured disturbance estimate.
std::string controller_interfaces_text(const ControllerConfig& configured,
                                       const std::vector<ControllerType>& types);
/// Their gains: the LQR's weights; the PID family's kp, ki, kd, k_heading and whether that is
/// the default tuning (made for the paper's hexacopter).
std::string controller_gains_text(const ControllerConfig& configured,
                                  const std::vector<ControllerType>& types);

struct ReferenceConfig {
  double rate_hz = 100.0;   ///< sampling rate of `flatflight reference` [Hz]
  double duration_s = 0.0;  ///< 0: one period of the trajectory (hover: 10 s)
};

/// What the simulation section said of the flight's length. The defaults follow the trajectory
/// (resolve_flight_length), so planning, which changes a path's duration, resolves them again.
struct FlightLengthGiven {
  std::optional<double> laps;             ///< simulation.laps
  std::string laps_text;                  ///< simulation.laps as written (for messages)
  std::optional<double> duration_s;       ///< simulation.duration_s
  std::optional<double> metrics_start_s;  ///< simulation.metrics_start_s
  std::optional<double> metrics_end_s;    ///< simulation.metrics_end_s
};

struct Config {
  sim::VehicleModel vehicle = sim::default_hexacopter();
  TrajectoryConfig trajectory;
  ControllerConfig controller;
  sim::ScenarioParams scenario = sim::scenario_preset("paper");
  sim::SimulationParams simulation;
  ReferenceConfig reference;
  /// `flatflight offboard`: the MAVLink link to the autopilot (offboard_params.h).
  offboard::OffboardParams link;
  FlightLengthGiven length_given;
};

/// Sets simulation.duration_s (given, laps x the period, or default_duration_s) and the
/// metrics' window for the configured trajectory: a planned path's from 0 to its end (the
/// hover after it reported apart), else from min(5 s, a quarter of the flight) to the end; a
/// given metrics_start_s or metrics_end_s wins,
/// and validates the simulation section. A defaulted duration longer than a flight may be is
/// left for the simulator to refuse (a 100,000-waypoint path may still be planned and checked).
/// ConfigError naming the key otherwise. Nothing for waypoints whose time allocation has not
/// run yet (flight::plan calls this again after it).
void resolve_flight_length(Config& c);
/// The metrics' window alone, for `trajectory` flown for simulation.duration_s (the rule above).
void resolve_metrics_window(Config& c, const Trajectory& trajectory);

/// What differs between the commands when the user says nothing.
struct ConfigDefaults {
  HeadingProfile::Mode heading = HeadingProfile::Mode::kRotating;
};

/// Largest configuration text (a file or one --set) accepted [bytes].
constexpr std::size_t kMaxConfigBytes = 1u << 20;
/// Most rows `flatflight reference` writes.
constexpr double kMaxReferenceRows = 1e7;

/// Loads the YAML text (empty: all defaults), applies the overrides ("a.b=value", the value
/// parsed as YAML) and validates. It does not plan: a waypoint path's time allocation and
/// corridor are flight::plan's (flight/flight_config.h), which also gives the loaders that do
/// both. Throws ConfigError naming the key, the value and what is
/// allowed. `source` names the text in messages (a file path).
Config parse_config(const std::string& yaml_text, const std::vector<std::string>& overrides,
                    const ConfigDefaults& defaults = {}, const std::string& source = "config");

/// A configuration text parsed once and then instantiated with different overrides (a
/// campaign's flights): parse(overrides) is parse_config(text, overrides, defaults, source),
/// the same Config or the same ConfigError, without reading the text again. The constructor
/// throws what parse_config throws for the text itself (not YAML, over 1 MiB, not a map).
/// Not thread-safe (yaml-cpp's nodes are not): one per thread.
class ConfigTemplate {
 public:
  explicit ConfigTemplate(const std::string& yaml_text, const ConfigDefaults& defaults = {},
                          const std::string& source = "config");
  Config parse(const std::vector<std::string>& overrides) const;
  /// parse(draws followed by overrides): the same Config or the same ConfigError, quicker for a
  /// campaign's flights. A draw ("vehicle.Jx_kgm2=0.031", "environment.wind.mean_ned_mps=[1,
  /// 2, 0]") that sets a plain number or 3 numbers of vehicle or environment goes onto the
  /// configuration of `overrides` resolved once (kept for the next calls with the same
  /// overrides, a few sets of them), followed by the validation of its section and the rule
  /// that reads it (link.thrust_lag_s auto: vehicle.motor_tau_s); those commute with the
  /// overrides when these set controller keys only, not the latency (a campaign's pass). Any
  /// other draw or override, a value that is not a finite number, a text whose keys are left
  /// to rules (not every value explicit: the defaults' rules read vehicle and environment keys)
  /// and every refusal parse the whole text as parse() does: the refusal is the text's, word for
  /// word. With Refusal::kUnworded a refusal by a section's validation on the resolved
  /// configuration throws that validation's message instead (a campaign draws again after a
  /// refusal and records only the last attempt's message: the others need no wording).
  enum class Refusal { kWorded, kUnworded };
  Config parse_drawn(const std::vector<std::string>& draws,
                     const std::vector<std::string>& overrides,
                     Refusal refusal = Refusal::kWorded) const;
  /// How many parse_drawn calls applied their draws to a resolved configuration, not to the
  /// text, unworded refusals included (for tests and benchmarks).
  std::size_t drawn_onto_resolved() const { return drawn_onto_resolved_; }

 private:
  struct Tree;
  struct Resolved {
    std::vector<std::string> overrides;
    std::optional<Config> config;  ///< empty: these overrides leave a rule to read the draws
  };
  std::shared_ptr<const Tree> tree_;
  ConfigDefaults defaults_;
  std::string source_;
  mutable std::vector<Resolved> resolved_;  ///< parse(overrides) of the last sets of overrides
  bool explicit_ = false;  ///< every key a rule resolves from vehicle or environment keys given
  mutable std::size_t drawn_onto_resolved_ = 0;
};

/// Reads the files (ConfigError if one is unreadable, not YAML or over 1 MiB) and merges them
/// in order, later keys winning (maps merge key by key, a value or list replaces the earlier
/// one), then parse_config with the overrides last. No file: the defaults.
Config load_config(const std::vector<std::string>& paths, const std::vector<std::string>& overrides,
                   const ConfigDefaults& defaults = {});
/// The merged text of load_config's files, before parsing (one file: its text as read).
std::string merged_config_text(const std::vector<std::string>& paths);

/// Builds the configured trajectory (a waypoint path's minimum-snap solve; no planning: that is
/// flight::plan's).
std::unique_ptr<Trajectory> make_trajectory(const TrajectoryConfig& c);

/// The configuration change that flies the trajectory k times slower, e.g.
/// "trajectory.lap_s = 19.05" (empty for a hover, which has no speed).
std::string slower_trajectory(const TrajectoryConfig& c, double k);

/// Default flight duration for a trajectory: a path with a single pass (a planned path) once
/// and 5 s at its end, a periodic one two periods, a hover 30 s [s].
double default_duration_s(const Trajectory& trajectory);

/// A list of 3 finite numbers written as YAML (e.g. "[1, 2, -3]"), read as the configuration
/// reads one (a command-line value's reader); ConfigError naming `what` otherwise.
Vec3 parse_vec3_value(const std::string& yaml_text, const std::string& what);

/// The config as YAML text, every value explicit (for `flatflight config` and run records).
std::string dump_config(const Config& c);

/// One configuration key, as the field lists describe it (docs/configuration.md).
struct ConfigKey {
  std::string path;           ///< dotted, e.g. "controller.pid.kp"
  std::string kind;           ///< "number", "3 numbers", "true / false", "a / b / c", ...
  std::string default_value;  ///< in the default configuration; empty: set by a rule
  std::string doc;
};
/// Every key of the configuration, in the order `flatflight config` prints them.
std::vector<ConfigKey> config_keys();
/// config_keys() as the Markdown table of docs/configuration.md.
std::string config_reference_markdown();

}  // namespace flatflight::io
