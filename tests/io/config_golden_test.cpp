// The configuration every shipped config, README example and aggressive-suite flight resolves
// to, as `flatflight config` prints it, compared byte for byte with the files under
// tests/io/golden/. A change to how configurations are read or written must leave these bytes
// alone, or change a golden file in the same commit and say why.
// FLATFLIGHT_WRITE_GOLDEN=1 writes the files instead of comparing (after a deliberate change).

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "flatflight/flight/flight_config.h"
#include "flatflight/flight/flight_setup.h"
#include "flatflight/io/benchmark_suite.h"
#include "flatflight/io/config.h"

namespace flatflight::io {
namespace {

struct GoldenCase {
  std::string name;
  std::vector<std::string> configs;  ///< relative to the source tree
  std::vector<std::string> overrides;
};

std::vector<GoldenCase> golden_cases() {
  std::vector<GoldenCase> cases = {
      {"defaults", {}, {}},
      {"paper", {"config/paper.yaml"}, {}},
      {"rectangle", {"config/rectangle.yaml"}, {}},
      {"racer_course", {"config/racer_course.yaml"}, {}},
      {"px4_sih", {"config/px4_sih.yaml"}, {}},
      {"heading_constant", {}, {"trajectory.heading=constant"}},
      {"ideal", {}, {"scenario=ideal"}},
      {"fast", {}, {"scenario=fast"}},
      {"no_latency", {}, {"controller.latency_compensation_s=0"}},
      {"drag_told", {}, {"controller.drag_compensation_b_per_s=[0.2,0.2,0.0667]"}},
      {"lap_4", {}, {"trajectory.lap_s=4"}},
      {"pid_bandwidth", {}, {"controller.type=pid_ff", "controller.pid.bandwidth_radps=3"}},
      {"fast_stack",
       {},
       {"vehicle.attitude.type=quaternion", "controller.output=attitude_rates",
        "controller.thrust_lead_s=0.035", "controller.tilt_lead_s=0.01"}},
      {"circle",
       {},
       {"trajectory.type=circle", "trajectory.heading=rate", "trajectory.heading_rate_radps=0.3"}},
      {"hover", {}, {"trajectory.type=hover", "trajectory.position_ned_m=[1,2,-3]"}},
      {"waypoints_constraints",
       {},
       {"trajectory.type=waypoints",
        "trajectory.waypoints_ned_m=[[0,0,-1],{position_ned_m: [2,0,-1], stop: true, hold_s: 1},"
        "{position_ned_m: [2,2,-2], velocity_ned_mps: [0,0.5,0]}, [3,3,-2]]",
        "trajectory.speed_mps=0.7"}},
      {"waypoints_along_path",
       {},
       {"trajectory.type=waypoints", "trajectory.heading=along_path",
        "trajectory.heading_min_speed_mps=0.2", "trajectory.time_allocation=weighted",
        "trajectory.time_weight=2", "trajectory.max_speed_mps=1.5", "trajectory.corridor_m=0.2"}},
      {"quad_reshaped",
       {},
       {"vehicle.airframe=quad_x", "vehicle.arm_length_m=0.25", "vehicle.mass_kg=1.2",
        "vehicle.mixer=airmode"}},
      {"link",
       {},
       {"link.autopilot=ardupilot", "link.end=land", "link.failsafe=land",
        "link.thrust.hover_throttle=0.45", "link.hover_estimator=false",
        "link.ramp_speed_mps=0.5"}},
      {"environment",
       {},
       {"environment.wind.mean_ned_mps=[1,2,0]", "environment.drag.enabled=false",
        "environment.motion_capture.latency_s=0.04", "environment.mismatch.mass_fraction=0.1",
        "simulation.seed=7", "simulation.laps=3", "reference.rate_hz=50"}},
  };
  for (const char* preset : {"hexa_paper", "racer_5in", "crazyflie", "hummingbird", "px4_sih"})
    cases.push_back({std::string("preset_") + preset,
                     {},
                     {std::string("vehicle.preset=") + preset, "scenario=ideal"}});
  for (const char* type : {"lqr_no_ff", "pid", "pid_ff", "se3", "small_angle"})
    cases.push_back(
        {std::string("controller_") + type, {}, {std::string("controller.type=") + type}});
  int i = 0;
  for (const SuiteFlight& f : benchmark_suite("aggressive"))
    cases.push_back({"suite_" + std::to_string(i++), {}, f.overrides});
  return cases;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ConfigGolden, EveryShippedConfigDumpsToItsRecordedBytes) {
  const std::string root = FLATFLIGHT_SOURCE_DIR;
  const bool write = std::getenv("FLATFLIGHT_WRITE_GOLDEN") != nullptr;
  for (const GoldenCase& g : golden_cases()) {
    std::vector<std::string> paths;
    for (const auto& p : g.configs) paths.push_back(root + "/" + p);
    SCOPED_TRACE(g.name);
    const std::string dumped = dump_config(flight::load_config(paths, g.overrides));
    const std::string file = root + "/tests/io/golden/" + g.name + ".yaml";
    if (write) {
      std::ofstream(file, std::ios::binary) << dumped;
      continue;
    }
    EXPECT_EQ(dumped, read_file(file)) << g.name << " differs from " << file;
  }
}

}  // namespace
}  // namespace flatflight::io
