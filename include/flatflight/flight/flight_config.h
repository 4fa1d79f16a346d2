#pragma once
// A configuration made ready to fly: parsed (io/config.h), then planned for a belief (belief.h).
// Planning is its own step: io::parse_config reads and validates; a waypoint path with
// trajectory.time_allocation or trajectory.corridor_m gets its segment times and inserted
// points here, with the vehicle the controller will believe, and the flight's default length
// follows the planned path.
//
// The loaders below are io's with the plan for a simulated flight added; `flatflight offboard`
// plans for the real vehicle instead (plan(c, real_vehicle_belief(c))).

#include <memory>
#include <string>
#include <vector>

#include "flatflight/flight/belief.h"
#include "flatflight/io/config.h"

namespace flatflight::flight {

/// Plans the configured waypoint path for `belief` when it asks for time allocation or a
/// corridor (times and inserted points become the configuration, `trajectory.planned` says
/// what was done) and resolves the flight's default length again. Any other configuration is
/// left as it is. Throws ConfigError or InfeasibleTrajectoryError as the planner does.
void plan(io::Config& c, const Belief& belief);

/// io::parse_config, then plan(c, simulated_belief(c)).
io::Config parse_config(const std::string& yaml_text, const std::vector<std::string>& overrides,
                        const io::ConfigDefaults& defaults = {},
                        const std::string& source = "config");

/// io::load_config, then plan(c, simulated_belief(c)).
io::Config load_config(const std::vector<std::string>& paths,
                       const std::vector<std::string>& overrides,
                       const io::ConfigDefaults& defaults = {});

/// io::ConfigTemplate whose parse() also plans for the simulated belief.
class ConfigTemplate {
 public:
  explicit ConfigTemplate(const std::string& yaml_text, const io::ConfigDefaults& defaults = {},
                          const std::string& source = "config");
  io::Config parse(const std::vector<std::string>& overrides) const;
  /// io::ConfigTemplate::parse_drawn, then planned as parse() plans.
  io::Config parse_drawn(
      const std::vector<std::string>& draws, const std::vector<std::string>& overrides,
      io::ConfigTemplate::Refusal refusal = io::ConfigTemplate::Refusal::kWorded) const;
  std::size_t drawn_onto_resolved() const { return parsed_.drawn_onto_resolved(); }

 private:
  io::ConfigTemplate parsed_;
};

}  // namespace flatflight::flight
