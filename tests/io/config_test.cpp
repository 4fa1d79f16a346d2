#include "flatflight/io/config.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "flatflight/core/errors.h"
#include "flatflight/flight/flight_config.h"
#include "flatflight/flight/flight_setup.h"
#include "support/matchers.h"
#include "support/temp_dir.h"

namespace flatflight::io {
namespace {
using flatflight::testing::ThrowsWithMessage;

TEST(Config, DefaultsAreThePapersExperiment) {
  const Config c = flight::parse_config("", {});
  EXPECT_EQ(c.scenario.name, "paper");
  EXPECT_EQ(c.trajectory.type, TrajectoryConfig::Type::kFigureEight);
  EXPECT_EQ(c.trajectory.figure_eight.lap_s, 15.0);
  EXPECT_EQ(c.trajectory.heading().mode, HeadingProfile::Mode::kRotating);
  EXPECT_EQ(c.simulation.duration_s, 30.0);  // two laps
  EXPECT_EQ(c.vehicle.airframe.rotors.size(), 6u);
  ConfigDefaults reference_defaults;
  reference_defaults.heading = HeadingProfile::Mode::kConstant;
  EXPECT_EQ(flight::parse_config("", {}, reference_defaults).trajectory.heading().mode,
            HeadingProfile::Mode::kConstant);
}

TEST(Config, OverridesSetAnyValue) {
  const Config c =
      flight::parse_config("", {"trajectory.lap_s=12", "trajectory.heading=constant",
                                "vehicle.mass_kg=2.0", "controller.q_position=[1, 2, 3]",
                                "scenario=ideal", "vehicle.airframe=quad_x", "simulation.seed=77"});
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
  const Config c = flight::parse_config(yaml, {"trajectory.lap_s=18"});
  EXPECT_EQ(c.trajectory.figure_eight.lap_s, 18.0);
  EXPECT_EQ(c.trajectory.figure_eight.alpha_m, 1.5);
  EXPECT_FALSE(c.scenario.wind.enabled);
  EXPECT_TRUE(c.scenario.drag.enabled);
}

TEST(Config, WaypointTrajectory) {
  const Config c = flight::parse_config(
      "trajectory:\n  type: waypoints\n  waypoints_ned_m: [[0, 0, -1], [2, 0, -1], [2, 2, -2]]\n"
      "  segment_s: [3, 4]\n",
      {});
  ASSERT_EQ(c.trajectory.type, TrajectoryConfig::Type::kWaypoints);
  EXPECT_EQ(c.trajectory.waypoints.waypoints_ned_m.size(), 3u);
  EXPECT_EQ(c.trajectory.heading().mode, HeadingProfile::Mode::kConstant);
  EXPECT_EQ(c.simulation.duration_s, 7.0 + 5.0);
  EXPECT_EQ(dump_config(flight::parse_config(dump_config(c), {})), dump_config(c));
  EXPECT_TRUE(ThrowsWithMessage<ConfigError>(
      [] {
        flight::parse_config("",
                             {"trajectory.type=waypoints", "trajectory.waypoints_ned_m=[[0, 0]]"});
      },
      "trajectory.waypoints_ned_m[0] = '[0, 0]' is not allowed: must be a list of 3 numbers"));
  EXPECT_TRUE(ThrowsWithMessage<ConfigError>(
      [] {
        flight::parse_config(
            "", {"trajectory.type=waypoints", "trajectory.waypoints_ned_m=[[0, 0, -1]]"});
      },
      "need at least 2"));
}

TEST(Config, DumpParsesBackToTheSameConfig) {
  const Config a =
      flight::parse_config("", {"trajectory.heading=rate", "trajectory.heading_rate_radps=0.2",
                                "vehicle.Jxz_kgm2=0.002", "controller.type=pid"});
  const Config b = flight::parse_config(dump_config(a), {});
  EXPECT_EQ(dump_config(a), dump_config(b));
  EXPECT_EQ(b.trajectory.heading().rate_radps, 0.2);
  EXPECT_EQ(b.vehicle.body.Jxz_kgm2, 0.002);
  EXPECT_EQ(b.controller.type, ControllerType::kPid);
}

TEST(Config, ATemplateParsedOnceGivesWhatParsingTheTextGives) {
  const std::string text = dump_config(flight::parse_config("", {"scenario=fast"}));
  const flight::ConfigTemplate base(text, {}, "base.yaml");
  const std::vector<std::vector<std::string>> cases = {
      {},
      {"vehicle.mass_kg=1.8", "controller.type=se3"},
      {"environment.wind.mean_ned_mps=[1, 2, 0]", "simulation.seed=7"},
      {"vehicle.mass_kg=2.1"},  // the earlier instantiation's values must not stay behind
  };
  for (const auto& o : cases)
    EXPECT_EQ(dump_config(base.parse(o)), dump_config(flight::parse_config(text, o)));
  EXPECT_EQ(base.parse({}).vehicle.body.mass_kg,
            flight::parse_config(text, {}).vehicle.body.mass_kg);
  // The same refusal, naming the same key.
  const auto message = [](const auto& f) {
    try {
      f();
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::vector<std::string> bad = {"vehicle.mass_kg=-1"};
  const std::string expected = message([&] { flight::parse_config(text, bad, {}, "base.yaml"); });
  EXPECT_NE(expected.find("mass_kg"), std::string::npos) << expected;
  EXPECT_EQ(message([&] { base.parse(bad); }), expected);
  EXPECT_THROW(flight::ConfigTemplate("[1, 2]"), ConfigError);
  EXPECT_THROW(flight::ConfigTemplate("a: [1"), ConfigError);
}

// A campaign's draws onto the resolved configuration (parse_drawn) against the same draws
// through the text: the field lists walked for every number and list of 3 of vehicle and
// environment, each set to values inside and outside what is allowed, on resolved bases of
// several vehicles and worlds and with several controllers' overrides: the same configuration
// to the byte, or the same refusal. A text that leaves rules to resolve (not every value given)
// takes the text's way, with the same results.
TEST(Config, DrawsOntoTheResolvedConfigurationGiveWhatTheTextGives) {
  // The dump, and what it writes as `auto`: the link's thrust lag and state delay.
  const auto message = [](const auto& f) {
    try {
      const Config c = f();
      return dump_config(c) +
             fmt::format("lag {} delay {}", c.link.thrust_lag_s, c.link.state_delay_s);
    } catch (const ConfigError& e) {
      return std::string("refused: ") + e.what();
    } catch (const std::exception& e) {
      return std::string("threw: ") + e.what();
    }
  };
  std::vector<ConfigKey> keys;
  for (const ConfigKey& k : config_keys())
    if ((k.path.rfind("vehicle.", 0) == 0 || k.path.rfind("environment.", 0) == 0) &&
        (k.kind == "number" || k.kind == "3 numbers") && !k.default_value.empty())
      keys.push_back(k);
  ASSERT_GE(keys.size(), 34u);
  const std::vector<std::vector<std::string>> bases = {
      {},
      {"scenario=fast", "vehicle.preset=racer_5in"},
      {"vehicle.preset=px4_sih"},
      {"vehicle.attitude.type=quaternion", "controller.output=attitude_rates"}};
  const std::vector<std::vector<std::string>> passes = {
      {"controller.type=flatness"}, {"controller.type=pid"}, {}};
  std::size_t compared = 0, refused = 0, unworded_refusals = 0;
  for (const auto& b : bases) {
    const Config resolved = flight::parse_config("", b);
    const std::string text = dump_config(resolved);
    const flight::ConfigTemplate base(text, {}, "base.yaml"), unworded(text, {}, "base.yaml");
    const std::string stiffer =
        fmt::format("vehicle.Jx_kgm2={}", 1.02 * resolved.vehicle.body.Jx_kgm2);
    std::size_t allowed = 0;
    for (const ConfigKey& k : keys) {
      const bool vec = k.kind == "3 numbers";
      const double x = vec ? 0.0 : std::stod(k.default_value);
      for (const double v : {1.3 * x + 0.01, 0.5 * x, 0.0, -1.0, 1e6}) {
        const std::string value = vec ? fmt::format("[{}, {}, 0]", v, -v) : fmt::format("{}", v);
        const std::vector<std::string> draws = {k.path + "=" + value, stiffer};
        const auto& pass = passes[compared % passes.size()];
        std::vector<std::string> all = draws;
        all.insert(all.end(), pass.begin(), pass.end());
        const std::string want = message([&] { return flight::parse_config(text, all); });
        EXPECT_EQ(message([&] { return base.parse_drawn(draws, pass); }), want)
            << k.path << "=" << value;
        ++compared;
        const bool refusal = want.rfind("refused", 0) == 0;
        refused += refusal;
        // Unworded (a campaign's attempts before the last): the same configuration or the
        // same refusal, or a refusal worded by the drawn section's validation.
        const std::string quick = message(
            [&] { return unworded.parse_drawn(draws, pass, ConfigTemplate::Refusal::kUnworded); });
        if (quick != want) {
          EXPECT_TRUE(refusal) << k.path << "=" << value << ": " << quick;
          EXPECT_EQ(quick.rfind("refused: " + k.path.substr(0, k.path.find('.') + 1), 0), 0u)
              << quick;
        }
        allowed += !refusal && k.path != "vehicle.max_tilt_deg";  // degrees: the text's way
      }
    }
    // Every allowed draw of a plain number went onto the resolved configuration; the refused
    // ones are worded by the text.
    EXPECT_EQ(base.drawn_onto_resolved(), allowed);
    // Unworded, the refusals by the drawn section's validation are made there too.
    unworded_refusals += unworded.drawn_onto_resolved() - allowed;
  }
  EXPECT_GT(refused, compared / 10);
  EXPECT_LT(refused, compared * 3 / 4);
  EXPECT_GT(unworded_refusals, refused / 4);
  // Rules left to resolve: a text without the inertia or the controller's latency, or with
  // them but with the controller's derived keys left out (the disturbance's lag: the motors').
  const auto without = [](const std::string& text, const std::vector<std::string>& drop) {
    std::istringstream in(text);
    std::string out;
    for (std::string line; std::getline(in, line);)
      if (std::none_of(drop.begin(), drop.end(), [&](const std::string& k) {
            return line.find(k + ":") != std::string::npos;
          }))
        out += line + "\n";
    return out;
  };
  const std::string full = dump_config(flight::parse_config("", {}));
  for (const std::string& text :
       {std::string(""), std::string("vehicle: {mass_kg: 1.6}\n"),
        std::string("vehicle: {Jx_kgm2: 0.03, Jy_kgm2: 0.03, Jz_kgm2: 0.058, Jxz_kgm2: 0}\n"
                    "controller: {latency_compensation_s: 0.02}\n"),
        without(full, {"Jx_kgm2", "Jy_kgm2", "Jz_kgm2", "Jxz_kgm2"}),
        without(full, {"latency_compensation_s"})}) {
    const flight::ConfigTemplate base(text, {}, "base.yaml");
    for (const std::vector<std::string>& draws : {std::vector<std::string>{"vehicle.mass_kg=2"},
                                                  {"environment.motion_capture.latency_s=0.035"},
                                                  {"vehicle.motor_tau_s=0.04"}})
      EXPECT_EQ(message([&] { return base.parse_drawn(draws, {}); }),
                message([&] { return flight::parse_config(text, draws); }));
    EXPECT_EQ(base.drawn_onto_resolved(), 0u);
  }
  // A pass whose overrides leave the controller's keys to rules that read the vehicle or the
  // motion capture, on the full text: the text's way too.
  const flight::ConfigTemplate base(full, {}, "base.yaml");
  for (const std::vector<std::string>& pass :
       {std::vector<std::string>{"controller.thrust_lead_s=auto"},
        {"controller.disturbance.thrust_lag_s=auto"},
        {"controller.latency_compensation_s= auto"}})
    for (const std::vector<std::string>& draws :
         {std::vector<std::string>{"vehicle.motor_tau_s=0.04"},
          {"environment.motion_capture.latency_s=0.035"}}) {
      std::vector<std::string> all = draws;
      all.insert(all.end(), pass.begin(), pass.end());
      EXPECT_EQ(message([&] { return base.parse_drawn(draws, pass); }),
                message([&] { return flight::parse_config(full, all); }))
          << pass[0] << " " << draws[0];
    }
  EXPECT_EQ(base.drawn_onto_resolved(), 0u);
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
      {{"controller.type=mpc"}, "", "flatness, lqr_no_ff, pid, pid_ff, se3, small_angle"},
      {{"scenario=outdoor"}, "", "'paper', 'fast', 'unknown' or 'ideal'"},
      // Command modes and the attitude loop that must accept them.
      {{"controller.output=torque"}, "", "controller.output = 'torque' is not allowed: use one of"},
      {{"controller.output=rates"},
       "",
       "controller.output = 'rates' is not allowed: vehicle.attitude.type = euler_cascade accepts "
       "only attitude_yaw_rate"},
      {{"controller.output=attitude_rates", "controller.type=pid_ff",
        "vehicle.attitude.type=quaternion"},
       "",
       "only controller.type = flatness flies it"},
      {{"vehicle.attitude.type=pid"}, "", "use one of euler_cascade, quaternion"},
      {{"vehicle.preset=x500"}, "", "use one of hexa_paper, racer_5in, crazyflie, hummingbird"},
      {{"controller.rates_tilt_gain_per_s=0"}, "", "rates_tilt_gain_per_s = 0"},
      {{"controller.thrust_adaptation_gain=-1"}, "", "thrust_adaptation_gain = -1"},
      {{"vehicle.max_body_rate_radps=0"}, "", "max_body_rate_radps = 0"},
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
      // Non-physical vehicles.
      {{"vehicle.Jz_kgm2=0.07"}, "", "at most the sum of the other two"},
      {{"vehicle.Jx_kgm2=0.1"}, "", "at most the sum of the other two"},
      {{"vehicle.rotors=[{position_b_m: [0.3, 0, 0], spin: 1}, {position_b_m: [0.3, 0, 0], "
        "spin: -1}, {position_b_m: [0.3, 0, 0], spin: 1}, {position_b_m: [0.3, 0, 0], spin: -1}]"},
       "",
       "rank < 4"},
      {{"vehicle.rotors=[{position_b_m: [0, 0, 0], spin: 1}, {position_b_m: [0, 0, 0], "
        "spin: -1}, {position_b_m: [0, 0, 0], spin: 1}, {position_b_m: [0, 0, 0], spin: -1}]"},
       "",
       "on the body z axis"},
      {{"vehicle.max_speed_radps=1e300"}, "", "vehicle.max_speed_radps = 1e+300"},
      // Sizes that would take unbounded memory or time: refused naming the key.
      {{"simulation.physics_rate_hz=1e10", "simulation.duration_s=0.001"},
       "",
       "simulation.physics_rate_hz = 1e+10"},
      {{"simulation.physics_rate_hz=1e6", "simulation.control_rate_hz=1e5",
        "simulation.duration_s=100"},
       "",
       "simulation.physics_rate_hz = 1e+06"},
      {{"simulation.physics_rate_hz=1e5", "simulation.control_rate_hz=1e5",
        "simulation.duration_s=100"},
       "",
       "at most 1e6 logged control steps"},
      {{"reference.rate_hz=1e5", "reference.duration_s=1e5"}, "", "at most 1e7 rows"},
      // The message names the key that was set, not a neighbour.
      {{"vehicle.attitude.rate_hz=0.001"}, "", "vehicle.attitude.rate_hz = 0.001"},
      {{"vehicle.attitude.rate_hz=5"},
       "",
       "vehicle.attitude.rate_hz = 5 with bandwidth_radps = 15"},
      {{"trajectory.lap_s=1e300"}, "", "trajectory.lap_s = 1e+300"},
      {{"simulation.laps=1e6"}, "", "simulation.laps = '1e6'"},
      {{"simulation.physics_rate_hz=1e9"}, "", "simulation.physics_rate_hz = 1e+09"},
      // Keys that are not words, explicit nulls.
      {{}, "? []\n", "config key = '[]' is not allowed: keys must be plain words"},
      {{"vehicle={[a]: 1}"}, "", "vehicle key = '[a]'"},
      {{"vehicle.mass_kg=~"}, "", "vehicle.mass_kg = 'null' is not allowed: must have a value"},
      {{}, "vehicle:\n  mass_kg:\n", "vehicle.mass_kg = 'null'"},
      {{"controller.pid.bandwidth_radps=0"}, "", "controller.pid.bandwidth_radps = '0'"},
  };
  for (const auto& c : cases)
    EXPECT_TRUE(ThrowsWithMessage<ConfigError>([&] { flight::parse_config(c.yaml, c.overrides); },
                                               c.needle))
        << (c.overrides.empty() ? c.yaml : c.overrides.front()) << " / " << c.needle;
}

TEST(Config, AHugeValueIsNotEchoedWhole) {
  std::string list = "[";
  for (int i = 0; i < 200000; ++i) list += "1, ";
  list += "1]";
  try {
    flight::parse_config("", {"vehicle.mass_kg=" + list});
    FAIL() << "accepted a list as the mass";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_LT(m.size(), 300u) << m.substr(0, 300);
    EXPECT_NE(m.find("vehicle.mass_kg"), std::string::npos);
    EXPECT_NE(m.find("characters)"), std::string::npos);
  }
}

TEST(Config, ATooLargeConfigurationIsRefusedBeforeParsing) {
  const std::string big(kMaxConfigBytes + 1, '#');
  EXPECT_TRUE(
      ThrowsWithMessage<ConfigError>([&] { flight::parse_config(big, {}); }, "at most 1 MiB"));
  const auto path = std::filesystem::temp_directory_path() / "flatflight_big_config.yaml";
  std::ofstream(path) << big;
  EXPECT_TRUE(
      ThrowsWithMessage<ConfigError>([&] { flight::load_config({path.string()}, {}); }, "1 MiB"));
  std::filesystem::remove(path);
}

TEST(Config, PidBandwidthSetsTheGainsByTheTuningRule) {
  const Config c =
      flight::parse_config("", {"controller.type=pid_ff", "controller.pid.bandwidth_radps=2"});
  EXPECT_EQ(c.controller.pid.kp, Vec3::Constant(12.0));
  EXPECT_EQ(c.controller.pid.kd, Vec3::Constant(6.0));
  EXPECT_EQ(c.controller.pid.ki, Vec3::Constant(8.0));
  EXPECT_DOUBLE_EQ(c.controller.pid.integrator_limit.x() * c.controller.pid.ki.x(), 3.0);
  EXPECT_TRUE(c.controller.pid.feed_forward);
  // The defaults are the rule at 2.5 rad/s with 3 m/s^2 of integrator authority.
  const PidParams d;
  const PidParams r = PidParams::tuned(2.5, 3.0);
  EXPECT_EQ(d.kp, r.kp);
  EXPECT_EQ(d.kd, r.kd);
  EXPECT_EQ(d.ki, r.ki);
  EXPECT_NEAR(d.integrator_limit.x(), r.integrator_limit.x(), 1e-15);
  EXPECT_GE(d.ki.x() * d.integrator_limit.x(), 2.0);
}

TEST(Config, WaypointsWithStopsHoldsAndVelocitiesParseAndDumpBack) {
  const Config c = flight::parse_config(
      "", {"trajectory.type=waypoints",
           "trajectory.waypoints_ned_m=[[0, 0, -1], {position_ned_m: [1, 0, -1], stop: true, "
           "hold_s: 2}, {position_ned_m: [1, 1, -1], velocity_ned_mps: [0, 0.5, 0]}, [0, 1, -1]]"});
  const auto& w = c.trajectory.waypoints;
  ASSERT_EQ(w.constraints.size(), 4u);
  EXPECT_TRUE(w.constraints[1].stop);
  EXPECT_EQ(w.constraints[1].hold_s, 2.0);
  ASSERT_TRUE(w.constraints[2].velocity_ned_mps.has_value());
  EXPECT_EQ(*w.constraints[2].velocity_ned_mps, Vec3(0, 0.5, 0));
  EXPECT_EQ(dump_config(flight::parse_config(dump_config(c), {})), dump_config(c));
  EXPECT_TRUE(ThrowsWithMessage<ConfigError>(
      [] {
        flight::parse_config("",
                             {"trajectory.type=waypoints",
                              "trajectory.waypoints_ned_m=[[0, 0, -1], {stop: true}, [1, 1, -1]]"});
      },
      "trajectory.waypoints_ned_m[1]"));
  EXPECT_TRUE(ThrowsWithMessage<ConfigError>(
      [] {
        flight::parse_config(
            "", {"trajectory.type=waypoints",
                 "trajectory.waypoints_ned_m=[[0, 0, -1], {position_ned_m: [1, 0, -1], "
                 "halt: 1}, [1, 1, -1]]"});
      },
      "unknown key 'trajectory.waypoints_ned_m[1].halt'"));
}

TEST(Config, UnreadableFile) {
  EXPECT_TRUE(ThrowsWithMessage<ConfigError>(
      [] { flight::load_config({std::string("/nonexistent/flatflight.yaml")}, {}); },
      "--config = '/nonexistent/flatflight.yaml' is not allowed: cannot be read"));
}

}  // namespace
}  // namespace flatflight::io

namespace flatflight::io {
namespace {

// The point-mass inertia of sim/vehicle_presets.h, written out: rotors weighing 0.4 m in all,
// at radius a in the plane (whatever their number), and a central body of 0.6 m with 0.4 m (a /
// 2)^2 about each axis.
Vec3 point_mass_inertia(double m, double a) {
  const double body = 0.4 * 0.6 * m * 0.25 * a * a;
  const double rotors = 0.4 * m * a * a;  // sum of m_r r^2 about z; half of it about x and y
  return Vec3(0.5 * rotors + body, 0.5 * rotors + body, rotors + body);
}

TEST(Config, AnArmOrAnAirframeReshapesThePresetItsRotorsAndItsInertia) {
  const Config hexa = flight::parse_config("", {});
  const double arm = hexa.vehicle.airframe.rotors.front().position_b_m.head<2>().norm();
  const double m = hexa.vehicle.body.mass_kg;
  // The arm alone: the preset's airframe (six rotors) at the new radius, the inertia of that
  // shape (4 times the rotors' and the body's at twice the arm).
  const Config longer =
      flight::parse_config("", {"vehicle.arm_length_m=" + std::to_string(2.0 * arm)});
  ASSERT_EQ(longer.vehicle.airframe.rotors.size(), 6u);
  for (const auto& r : longer.vehicle.airframe.rotors)
    EXPECT_NEAR(r.position_b_m.head<2>().norm(), 2.0 * arm, 1e-12);
  const Vec3 J2 = point_mass_inertia(m, 2.0 * arm);
  EXPECT_NEAR(longer.vehicle.body.Jx_kgm2, J2.x(), 1e-12);
  EXPECT_NEAR(longer.vehicle.body.Jz_kgm2, J2.z(), 1e-12);
  // The airframe alone: four rotors at the preset's arm, and their inertia.
  const Config quad = flight::parse_config("", {"vehicle.airframe=quad_x"});
  ASSERT_EQ(quad.vehicle.airframe.rotors.size(), 4u);
  EXPECT_NEAR(quad.vehicle.airframe.rotors[2].position_b_m.head<2>().norm(), arm, 1e-12);
  EXPECT_NEAR(quad.vehicle.body.Jz_kgm2, point_mass_inertia(m, arm).z(), 1e-12);
  // A mass alone on a reshaped preset scales it; an inertia given is kept as given.
  const Config heavy = flight::parse_config(
      "", {"vehicle.airframe=quad_x", "vehicle.mass_kg=" + std::to_string(1.5 * m)});
  EXPECT_NEAR(heavy.vehicle.body.Jz_kgm2, 1.5 * quad.vehicle.body.Jz_kgm2, 1e-9);
  const Config given = flight::parse_config("", {"vehicle.arm_length_m=0.5", "vehicle.Jx_kgm2=0.02",
                                                 "vehicle.Jy_kgm2=0.02", "vehicle.Jz_kgm2=0.03"});
  EXPECT_EQ(given.vehicle.body.Jz_kgm2, 0.03);
}

TEST(Config, SeveralFilesMergeInOrderLaterKeysWinAndSetComesLast) {
  const flatflight::testing::TempDir dir;
  const std::string vehicle = dir / "vehicle.yaml", mission = dir / "mission.yaml";
  std::ofstream(vehicle) << "vehicle:\n  preset: hummingbird\n  max_tilt_deg: 40\n"
                            "trajectory:\n  lap_s: 20\n"
                            "controller:\n  disturbance: {enabled: true, bandwidth_radps: 5}\n";
  std::ofstream(mission) << "trajectory:\n  type: circle\n  radius_m: 1.5\n"
                            "vehicle:\n  max_tilt_deg: 45\n"
                            "controller:\n  disturbance: {bandwidth_radps: 8}\n";
  const Config c = flight::load_config({vehicle, mission}, {"trajectory.radius_m=2"});
  EXPECT_EQ(c.vehicle.preset, "hummingbird");                     // from the first only
  EXPECT_NEAR(c.vehicle.max_tilt_rad, 45.0 * kDegToRad, 1e-12);   // the later file wins
  EXPECT_EQ(c.trajectory.type, TrajectoryConfig::Type::kCircle);  // maps merge key by key
  EXPECT_EQ(c.trajectory.figure_eight.lap_s, 20.0);               // ... keeping earlier keys
  EXPECT_EQ(c.trajectory.circle.radius_m, 2.0);                   // --set comes last
  // Maps merge at every depth: the third level keeps the first file's enabled.
  EXPECT_TRUE(c.controller.lqr.disturbance.enabled);
  EXPECT_EQ(c.controller.lqr.disturbance.bandwidth_radps, 8.0);
  // The other order: the first file's tilt wins now.
  EXPECT_NEAR(flight::load_config({mission, vehicle}, {}).vehicle.max_tilt_rad, 40.0 * kDegToRad,
              1e-12);
  std::ofstream(mission) << "trajectory: [1, 2\n";
  EXPECT_TRUE(ThrowsWithMessage<ConfigError>(
      [&] {
        flight::load_config({vehicle, mission}, {});
      },
      mission + ": not valid YAML"));
}

}  // namespace
}  // namespace flatflight::io

namespace flatflight::io {
namespace {

TEST(Config, APlannedConfigDumpsToTextThatReplaysItExactly) {
  // The fuzzer's property for planned paths: the planner's times and points, and its note,
  // survive dump -> parse -> dump byte for byte (the replayed config does not plan again).
  const Config c =
      flight::parse_config("", {"trajectory.type=waypoints", "trajectory.time_allocation=fastest",
                                "trajectory.corridor_m=0.05"});
  const std::string once = dump_config(c);
  EXPECT_NE(once.find("planned: segment_s chosen by time_allocation=fastest; 4 waypoints inserted"),
            std::string::npos);
  EXPECT_EQ(dump_config(flight::parse_config(once, {})), once);
}

TEST(Config, ADatasheetsMaxThrustGivesKfAtTheTopSpeedGivenBesideIt) {
  // 9 N per rotor at 2500 rad/s (a 5-inch motor's datasheet): kf = 9 / 2500^2, whichever order
  // the keys come in, so that every rotor at the top speed lifts 9 N.
  for (const auto& keys :
       {std::vector<std::string>{"vehicle.max_thrust_N=9", "vehicle.max_speed_radps=2500"},
        std::vector<std::string>{"vehicle.max_speed_radps=2500", "vehicle.max_thrust_N=9"}}) {
    const Config c = flight::parse_config("", keys);
    EXPECT_DOUBLE_EQ(c.vehicle.airframe.kf_N_per_radps2, 9.0 / (2500.0 * 2500.0));
    EXPECT_DOUBLE_EQ(c.vehicle.airframe.max_thrust_N(), 6 * 9.0);  // the hexacopter's six
  }
  // The preset's top speed when none is given; the dump records kf, which replays it.
  const Config hexa = flight::parse_config("", {"vehicle.max_thrust_N=5"});
  EXPECT_DOUBLE_EQ(hexa.vehicle.airframe.kf_N_per_radps2, 5.0 / (900.0 * 900.0));
  EXPECT_EQ(flight::parse_config(dump_config(hexa), {}).vehicle.airframe.kf_N_per_radps2,
            hexa.vehicle.airframe.kf_N_per_radps2);
  EXPECT_TRUE(ThrowsWithMessage<ConfigError>(
      [] {
        flight::parse_config("", {"vehicle.max_thrust_N=9", "vehicle.kf_N_per_radps2=1e-6"});
      },
      "vehicle.max_thrust_N = '9' is not allowed: give it or vehicle.kf_N_per_radps2, not both"));
  EXPECT_TRUE(
      ThrowsWithMessage<ConfigError>([] { flight::parse_config("", {"vehicle.max_thrust_N=0"}); },
                                     "vehicle.max_thrust_N = '0' is not allowed: must be > 0 N"));
  EXPECT_TRUE(ThrowsWithMessage<ConfigError>(
      [] { flight::parse_config("", {"vehicle.max_thrust_N=1e9"}); },
      "gives kf_N_per_radps2 = 1235 at max_speed_radps = 900: it must be in [1e-12, 1]"));
}

TEST(Config, ASpeedPathsFixIsASpeedEvenWhenTheCorridorWroteItsTimes) {
  // The user set speed_mps; the corridor's inserted points put the times into segment_s. The
  // fix names speed_mps (uniformly slower times keep the same inserted points), and it fits.
  const std::vector<std::string> keys = {
      "trajectory.type=waypoints",
      "trajectory.waypoints_ned_m=[[0, 0, -1], [5, 0, -1], [5, 5, -1], [0, 5, -1]]",
      "trajectory.speed_mps=30", "trajectory.corridor_m=0.3", "simulation.force=true"};
  const Config c = flight::parse_config("", keys);
  ASSERT_GT(c.trajectory.waypoints.waypoints_ned_m.size(), 4u);  // points were inserted
  EXPECT_EQ(slower_trajectory(c.trajectory, 12.0), "trajectory.speed_mps=2.5");
  // A segment_s the user gave is scaled as given.
  std::vector<std::string> timed = keys;
  timed[2] = "trajectory.segment_s=[1, 2, 3]";
  const Config t = flight::parse_config("", timed);
  EXPECT_EQ(slower_trajectory(t.trajectory, 2.0).rfind("trajectory.segment_s=[", 0), 0u);
}

}  // namespace
}  // namespace flatflight::io
