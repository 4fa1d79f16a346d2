// The field lists as the one description of every key: each key is listed once, every value
// `flatflight config` prints is a listed key, every listed key is accepted, and the reference in
// docs/configuration.md is the lists' own.

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <set>
#include <sstream>

#include "flatflight/flight/flight_config.h"
#include "flatflight/flight/flight_setup.h"
#include "flatflight/io/config.h"
#include "flatflight/io/vehicle_presets.h"
#include "support/matchers.h"

namespace flatflight::io {
namespace {
using flatflight::testing::ThrowsWithMessage;

std::set<std::string> listed_paths() {
  std::set<std::string> paths;
  for (const ConfigKey& k : config_keys()) paths.insert(k.path);
  return paths;
}

void leaf_paths(const YAML::Node& n, const std::string& prefix, std::set<std::string>& out) {
  if (!n.IsMap()) {
    out.insert(prefix);
    return;
  }
  for (const auto& kv : n)
    leaf_paths(kv.second, (prefix.empty() ? "" : prefix + ".") + kv.first.Scalar(), out);
}

TEST(ConfigKeys, EachKeyIsListedOnceWithADescription) {
  std::set<std::string> seen;
  for (const ConfigKey& k : config_keys()) {
    EXPECT_TRUE(seen.insert(k.path).second) << k.path << " is listed twice";
    EXPECT_FALSE(k.doc.empty()) << k.path;
    EXPECT_FALSE(k.kind.empty()) << k.path;
  }
  EXPECT_GT(seen.size(), 100u);
}

TEST(ConfigKeys, EveryPrintedValueIsAListedKey) {
  const std::set<std::string> listed = listed_paths();
  // Configurations that print every optional key between them.
  const std::vector<std::vector<std::string>> configs = {
      {},
      {"trajectory.type=circle", "trajectory.heading=rate"},
      {"trajectory.type=hover"},
      {"trajectory.type=waypoints", "trajectory.heading=along_path", "trajectory.max_speed_mps=1",
       "trajectory.max_accel_mps2=2", "trajectory.max_body_rate_radps=3",
       "trajectory.corridor_m=0.3", "trajectory.time_allocation=fastest"},
  };
  for (const auto& o : configs) {
    std::set<std::string> printed;
    leaf_paths(YAML::Load(dump_config(flight::parse_config("", o))), "", printed);
    for (const auto& p : printed) EXPECT_TRUE(listed.count(p)) << p << " is printed, not listed";
  }
}

TEST(ConfigKeys, EveryListedKeyWithADefaultIsAcceptedAtIt) {
  for (const ConfigKey& k : config_keys()) {
    if (k.default_value.empty() || k.default_value == "none" || k.kind == "list" ||
        k.path.rfind("trajectory.", 0) == 0)
      continue;
    EXPECT_NO_THROW(flight::parse_config("", {k.path + "=" + k.default_value})) << k.path;
  }
}

TEST(ConfigKeys, AnUnlistedKeyIsRefusedWithTheListedOnes) {
  EXPECT_TRUE(
      ThrowsWithMessage<ConfigError>([] { flight::parse_config("", {"environment.wind.speed=3"}); },
                                     "unknown key 'environment.wind.speed'"));
}

TEST(ConfigKeys, TheReferenceInDocsIsTheFieldLists) {
  std::ifstream in(std::string(FLATFLIGHT_SOURCE_DIR) + "/docs/configuration.md");
  std::ostringstream s;
  s << in.rdbuf();
  const std::string doc = s.str();
  const std::string table = config_reference_markdown();
  EXPECT_NE(doc.find(table), std::string::npos)
      << "docs/configuration.md is not the field lists' table: run "
         "`flatflight config --reference` and paste its output";
}

// The trajectory's keys depend on its type and are read by hand: each name must be written once
// in its section's source (its row), which the reader, the writer and the lister all use; the
// rest of its keys come from field lists (config_fields.h).
// The preset key's description lists the presets by hand: it must name every compiled one.
TEST(ConfigKeys, ThePresetKeyNamesEveryVehiclePreset) {
  for (const ConfigKey& k : config_keys())
    if (k.path == "vehicle.preset") {
      EXPECT_NE(k.doc.find(vehicle_preset_names()), std::string::npos) << k.doc;
    }
}

TEST(ConfigKeys, EachTrajectoryKeyIsSpelledOnceInItsSection) {
  // The section's sources: the section, its waypoint lists, the names they share.
  std::ostringstream text;
  for (const char* file : {"config_trajectory.cpp", "config_waypoints.cpp", "config_sections.h"}) {
    std::ifstream in(std::string(FLATFLIGHT_SOURCE_DIR) + "/src/io/" + file);
    ASSERT_TRUE(in) << file;
    text << in.rdbuf();
  }
  const std::string source = text.str();
  // A waypoint's own map (trajectory.waypoints_ned_m's entries) has a position_ned_m too.
  const std::set<std::string> entry_keys = {"position_ned_m"};
  int by_hand = 0;
  for (const ConfigKey& k : config_keys()) {
    if (k.path.rfind("trajectory.", 0) != 0) continue;
    const std::string leaf = k.path.substr(11), quoted = "\"" + leaf + "\"";
    std::size_t count = 0;
    for (std::size_t at = source.find(quoted); at != std::string::npos;
         at = source.find(quoted, at + 1))
      ++count;
    EXPECT_LE(count, entry_keys.count(leaf) ? 2u : 1u)
        << k.path << " is spelled " << count << " times";
    by_hand += count > 0;
  }
  EXPECT_GE(by_hand, 15);
}

// The PID gains were read and never validated (the check sat after a return).
TEST(ConfigKeys, PidGainsAreValidated) {
  EXPECT_TRUE(ThrowsWithMessage<ConfigError>(
      [] { flight::parse_config("", {"controller.pid.kp=[-5,-5,-5]"}); }, "controller.pid."));
  EXPECT_NO_THROW(flight::parse_config("", {"controller.pid.kp=[5,5,5]"}));
}

}  // namespace
}  // namespace flatflight::io

namespace flatflight::io {
namespace {
// Command-line values go through the configuration's own reader.
TEST(ConfigValues, AVectorOnTheCommandLineIsReadAsTheConfigurationReadsOne) {
  EXPECT_EQ(parse_vec3_value("[1, -2, 3.5]", "--spawn"), Vec3(1, -2, 3.5));
  EXPECT_TRUE(flatflight::testing::ThrowsWithMessage<ConfigError>(
      [] { parse_vec3_value("[1, .nan, 2]", "--spawn"); },
      "--spawn[1] = '.nan' is not allowed: must be a finite number"));
  for (const char* bad : {"[1, 2]", "[1, 2, 3, 4]", "x", "[1, 2, 0x10]", "[1, 2"})
    EXPECT_TRUE(flatflight::testing::ThrowsWithMessage<ConfigError>(
        [&] { parse_vec3_value(bad, "--spawn"); }, "--spawn"))
        << bad;
}
}  // namespace
}  // namespace flatflight::io
