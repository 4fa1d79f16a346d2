#pragma once
// A robustness campaign (YAML, e.g. config/robustness.yaml):
//
//   base: paper.yaml            # a configuration file or a list of them (relative to the spec;
//                               # absent: the defaults), merged as --config merges them; or
//   base_config: {...}          # the configuration inline (what a resolved spec carries)
//   set: [scenario=paper]       # overrides applied to the base, as --set
//   flights: 1000               # flights per controller, at most 1e6
//   seed: 1
//   controllers: [flatness, pid_ff]   # optional: each flight flown by each, on the same draws
//   failure: {max_error_m: 0.3}  # optional: a flight flown to its end whose largest 3-D error
//                                # passes this is a failure too (status exceeded); default
//                                # the base's trajectory.corridor_m when it has one
//   parameters:                 # any configuration key, its value drawn per flight:
//     vehicle.mass_kg: {dist: uniform, low: 0.7, high: 1.3, scale_base: true}
//     environment.wind.mean_ned_mps: {dist: uniform, low: [-5, -5, 0], high: [5, 5, 0]}
//     vehicle.motor_tau_s: {dist: log_uniform, low: 0.015, high: 0.06}
//     environment.mismatch.kf_fraction: {dist: normal, mean: 0, std: 0.05, low: -0.1, high: 0.1}
//     vehicle.airframe: {dist: choice, values: [hexa_x, hexa_plus]}
//
// Distributions: uniform [low, high); normal (std >= 0), truncated to [low, high] when given
// (redrawn, at most 64 times, then the nearer bound); log_uniform (0 < low <= high); choice
// (equally likely). low / high / mean / std are numbers, or lists for a vector key (one value
// per axis, each axis drawn on its own). scale_base: the draw multiplies the base's value of
// the key (a factor: mass +-30% is uniform 0.7..1.3).
//
// Each value is a pure function of (seed, flight, the key, the attempt) (counter_rng.h). A
// flight whose drawn configuration is not allowed (the configuration's own validation, e.g. a
// negative mass) is drawn again, attempt 1, 2, ... up to max_attempts (10), then recorded as
// invalid with the message; the attempts are in the results.
//
// The base is resolved once into its full configuration (every value explicit); the runner
// sets each flight's drawn numbers on it once resolved per controller pass
// (io::ConfigTemplate::parse_drawn), with the configuration's results and refusals. A drawn
// vehicle value changes the vehicle and what the controller is designed for (the controller
// knows its vehicle); environment.mismatch.* is what it does not know (the true vehicle
// heavier, its rotors weaker); a drawn environment value changes the world, not what the
// controller compensates (its latency_compensation_s stays the base's unless drawn too).

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "flatflight/io/config.h"

namespace flatflight::campaign {

struct Distribution {
  enum class Kind { kUniform, kNormal, kLogUniform, kChoice };
  Kind kind = Kind::kUniform;
  std::size_t axes = 1;                          ///< 1 for a scalar key, 3 for a vector one
  std::vector<double> low, high, mean, std_dev;  ///< per axis (size axes); NaN: not given
  std::vector<std::string> choices;              ///< kChoice: the values as YAML text
  bool scale_base = false;
};

struct Parameter {
  std::string key;  ///< section.key, as --set spells it
  Distribution dist;
  std::vector<double> base;  ///< scale_base: the base's value of the key (per axis)
};

/// What else makes a flight a failure: a diverged, infeasible or invalid one always is.
struct FailureRule {
  double max_error_m = std::numeric_limits<double>::quiet_NaN();  ///< NaN: no bound
};

struct CampaignSpec {
  std::string name;       ///< the spec file's name
  std::string base_yaml;  ///< the base configuration, every value explicit
  std::size_t flights = 100;
  std::uint64_t seed = 1;
  std::vector<std::string> controllers;  ///< controller.type per pass; one entry at least
  /// The base's controller section: what each pass flies with. A pass whose law cannot fly it
  /// (body rates, the disturbance estimate) flies it through io::fallback_overrides, as
  /// `compare` does, and the summary table says so.
  io::ControllerConfig base_controller;
  std::vector<Parameter> parameters;
  int max_attempts = 10;
  FailureRule failure;
  std::string parameters_yaml;  ///< the parameters section as given (for resolved_yaml)
};

constexpr std::size_t kMaxCampaignFlights = 1000000;

/// Parses a campaign (text; relative base paths from base_dir). Throws ConfigError naming the
/// key, the value and what is allowed (an unknown key, low > high, a negative std, a key the
/// configuration does not have, a controller that does not exist).
CampaignSpec parse_campaign(const std::string& text, const std::string& base_dir,
                            const std::string& name);
/// Reads and parses a campaign file (ConfigError if unreadable or over 1 MiB).
CampaignSpec load_campaign(const std::string& path);

/// The campaign as one self-contained text (the base inline as base_config, no file to read):
/// what is sent to the workers of a cluster. Parses back to the same campaign.
std::string resolved_yaml(const CampaignSpec& spec);

/// One flight's draw: the overrides (drawn values as --set strings, then controller.type) and
/// the values for the results table (per parameter and axis; a choice as its index).
struct Draw {
  std::vector<std::string> overrides;
  std::vector<double> values;
  std::vector<std::string> texts;  ///< the values as written into the configuration
};
Draw draw(const CampaignSpec& spec, std::size_t flight, int attempt);

/// The results table's columns for the drawn values: key, or key[i] for a vector key.
std::vector<std::string> value_columns(const CampaignSpec& spec);

}  // namespace flatflight::campaign
