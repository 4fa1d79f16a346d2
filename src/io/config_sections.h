#pragma once
// Internal to flatflight (not installed): the configuration's sections whose rules between keys
// are written by hand around the field lists (config_fields.h), one file each.

#include <yaml-cpp/yaml.h>

#include "flatflight/io/config.h"
#include "yaml_reader.h"

namespace flatflight::io {

/// vehicle: a preset first; airframe and arm_length_m give the rotors; changing the mass or
/// the rotors without the inertia takes the point-mass model's inertia (config_vehicle.cpp).
void parse_vehicle(Section s, sim::VehicleModel& v);

/// trajectory: its type decides which keys apply (config_trajectory.cpp).
void parse_trajectory(Section s, TrajectoryConfig& t, const ConfigDefaults& d);
void write_trajectory(YAML::Emitter& e, const TrajectoryConfig& t);
/// The trajectory's keys for config_keys(), prefixed "trajectory.".
void list_trajectory_keys(std::vector<ConfigKey>& out);
/// The keys of a waypoint given as a map (trajectory.waypoints_ned_m's entries): read by
/// parse_waypoint_list, written by write_trajectory.
inline constexpr const char* kEntryPosition = "position_ned_m";
inline constexpr const char* kEntryStop = "stop";
inline constexpr const char* kEntryHold = "hold_s";
inline constexpr const char* kEntryVelocity = "velocity_ned_mps";
inline constexpr const char* kEntryPsi = "psi_rad";
/// A waypoint list (trajectory.waypoints_ned_m, or a waypoints file's) into w's points and
/// constraints; list_key names it in errors (config_waypoints.cpp).
void parse_waypoint_list(const YAML::Node& list, const std::string& list_key, WaypointParams& w);

/// controller: returns true when latency_compensation_s is left to the scenario (absent or
/// "auto"); `v` decides which outputs its attitude loop accepts (config_controller.cpp).
bool parse_controller(Section s, ControllerConfig& c, const sim::VehicleModel& v);

/// Every key that a rule resolves from vehicle or environment keys is given in the text (a
/// dump_config's is): what ConfigTemplate::parse_drawn needs to apply draws to the resolved
/// configuration (config_draws.cpp).
bool every_rule_input_given(const YAML::Node& root);

}  // namespace flatflight::io
