#include "flatflight/io/config.h"

#include "flatflight/core/errors.h"
#include "support/matchers.h"

namespace flatflight::io {
namespace {
using flatflight::testing::ThrowsWithMessage;

TEST(Config, DefaultsAreThePapersExperiment) {
  const Config c = parse_config("", {});
  EXPECT_EQ(c.scenario.name, "paper");
  EXPECT_EQ(c.trajectory.type, TrajectoryConfig::Type::kFigureEight);
  EXPECT_EQ(c.trajectory.figure_eight.lap_s, 15.0);
  EXPECT_EQ(c.trajectory.heading().mode, HeadingProfile::Mode::kRotating);
  EXPECT_EQ(c.simulation.duration_s, 30.0);  // two laps
  EXPECT_EQ(c.vehicle.airframe.rotors.size(), 6u);
  ConfigDefaults reference_defaults;
  reference_defaults.heading = HeadingProfile::Mode::kConstant;
  EXPECT_EQ(parse_config("", {}, reference_defaults).trajectory.heading().mode,
            HeadingProfile::Mode::kConstant);
}

TEST(Config, OverridesSetAnyValue) {
  const Config c =
      parse_config("", {"trajectory.lap_s=12", "trajectory.heading=constant", "vehicle.mass_kg=2.0",
                        "controller.q_position=[1, 2, 3]", "scenario=ideal",
                        "vehicle.airframe=quad_x", "simulation.seed=77"});
  EXPECT_EQ(c.trajectory.figure_eight.lap_s, 12.0);
  EXPECT_EQ(c.simulation.duration_s, 24.0);
  EXPECT_EQ(c.trajectory.heading().mode, HeadingProfile::Mode::kConstant);
  EXPECT_EQ(c.vehicle.body.mass_kg, 2.0);
  EXPECT_EQ(c.controller.lqr.q_position, Vec3(1, 2, 3));
  EXPECT_FALSE(c.scenario.drag.enabled);
  EXPECT_EQ(c.vehicle.airframe.rotors.size(), 4u);
  EXPECT_EQ(c.simulation.seed, 77u);
}

TEST(Config, FileValuesAndOverridesCombine) {
  const std::string yaml =
      "scenario: paper\n"
      "trajectory:\n  lap_s: 20\n  alpha_m: 1.5\n"
      "environment:\n  wind:\n    enabled: false\n";
  const Config c = parse_config(yaml, {"trajectory.lap_s=18"});
  EXPECT_EQ(c.trajectory.figure_eight.lap_s, 18.0);
  EXPECT_EQ(c.trajectory.figure_eight.alpha_m, 1.5);
  EXPECT_FALSE(c.scenario.wind.enabled);
  EXPECT_TRUE(c.scenario.drag.enabled);
}

TEST(Config, WaypointTrajectory) {
  const Config c = parse_config(
      "trajectory:\n  type: waypoints\n  waypoints_ned_m: [[0, 0, -1], [2, 0, -1], [2, 2, -2]]\n"
      "  segment_s: [3, 4]\n",
      {});
  ASSERT_EQ(c.trajectory.type, TrajectoryConfig::Type::kWaypoints);
  EXPECT_EQ(c.trajectory.waypoints.waypoints_ned_m.size(), 3u);
  EXPECT_EQ(c.trajectory.heading().mode, HeadingProfile::Mode::kConstant);
  EXPECT_EQ(c.simulation.duration_s, 7.0 + 5.0);
  EXPECT_EQ(dump_config(parse_config(dump_config(c), {})), dump_config(c));
  EXPECT_TRUE(ThrowsWithMessage<ConfigError>(
      [] {
        parse_config("", {"trajectory.type=waypoints", "trajectory.waypoints_ned_m=[[0, 0]]"});
      },
      "trajectory.waypoints_ned_m[0] = '[0, 0]' is not allowed: must be a list of 3 numbers"));
  EXPECT_TRUE(ThrowsWithMessage<ConfigError>(
      [] {
        parse_config("", {"trajectory.type=waypoints", "trajectory.waypoints_ned_m=[[0, 0, -1]]"});
      },
      "need at least 2"));
}

TEST(Config, DumpParsesBackToTheSameConfig) {
  const Config a = parse_config("", {"trajectory.heading=rate", "trajectory.heading_rate_radps=0.2",
                                     "vehicle.Jxz_kgm2=0.002", "controller.type=pid"});
  const Config b = parse_config(dump_config(a), {});
  EXPECT_EQ(dump_config(a), dump_config(b));
  EXPECT_EQ(b.trajectory.heading().rate_radps, 0.2);
  EXPECT_EQ(b.vehicle.body.Jxz_kgm2, 0.002);
  EXPECT_EQ(b.controller.type, ControllerType::kPid);
}

struct BadCase {
  std::vector<std::string> overrides;
  std::string yaml;
  std::string needle;
};

TEST(Config, BadInputNamesTheKeyTheValueAndTheRule) {
  const BadCase cases[] = {
      {{"vehicle.mass_kg=0"}, "", "mass_kg = 0"},
      {{"vehicle.mass_kg=-1.5"}, "", "must be > 0"},
      {{"vehicle.mass_kg=.nan"},
       "",
       "vehicle.mass_kg = '.nan' is not allowed: must be a finite number"},
      {{"vehicle.mass_kg=nan"}, "", "vehicle.mass_kg = 'nan'"},
      {{"trajectory.lap_s=fast"},
       "",
       "trajectory.lap_s = 'fast' is not allowed: must be a finite number"},
      {{"trajectory.lapse=3"}, "", "unknown key 'trajectory.lapse'"},
      {{}, "vehicel:\n  mass_kg: 1\n", "unknown key 'vehicel'"},
      {{"trajectory.heading=sideways"}, "", "constant, rotating, rate"},
      {{"controller.type=mpc"}, "", "flatness, lqr_no_ff, pid, small_angle"},
      {{"scenario=outdoor"}, "", "'paper' or 'ideal'"},
      {{"controller.q_position=[1, 2]"}, "", "list of 3 numbers"},
      {{"controller.r_yaw_rate=0"}, "", "controller.r_yaw_rate = 0"},
      {{"vehicle.max_tilt_deg=95"}, "", "(0, 90)"},
      {{"vehicle.max_speed_radps=300"}, "", "does not lift"},
      {{"simulation.control_rate_hz=300"}, "", "whole multiple"},
      {{"environment.wind.enabled=maybe"}, "", "true or false"},
      {{"trajectory"}, "", "section.key=value"},
      {{"scenario.name=x"}, "scenario: paper\n", "'scenario' holds a value"},
      {{}, "- 1\n- 2\n", "top level"},
      {{}, "vehicle: [1, 2]\n", "must be a section"},
      {{}, "vehicle: {mass_kg: 1\n", "not valid YAML"},
  };
  for (const auto& c : cases)
    EXPECT_TRUE(
        ThrowsWithMessage<ConfigError>([&] { parse_config(c.yaml, c.overrides); }, c.needle))
        << (c.overrides.empty() ? c.yaml : c.overrides.front());
}

TEST(Config, UnreadableFile) {
  EXPECT_TRUE(ThrowsWithMessage<ConfigError>(
      [] { load_config(std::string("/nonexistent/flatflight.yaml"), {}); }, "cannot read"));
}

}  // namespace
}  // namespace flatflight::io
