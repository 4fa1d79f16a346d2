// The aggressive-flight benchmark of the fast-flight issue: bounds near what was measured
// (`flatflight compare --suite aggressive`, README "Fast flight") beside the issue's.

#include "flatflight/io/benchmark_suite.h"

#include <gtest/gtest.h>

#include <map>

#include "flatflight/flight/flight_config.h"
#include "flatflight/flight/flight_setup.h"
#include "flatflight/io/config.h"
#include "support/matchers.h"

namespace flatflight::io {
namespace {

constexpr double kRegression = 1.3;

struct Measured {
  double rms_m;
  double max_m;
};

// Measured rms and max 3-D error [m], seed 1.
const std::map<std::string, Measured> kMeasured = {
    {"figure eight 5 m at 11.2 m/s|ideal|flatness attitude_rates", {0.0017, 0.0029}},
    {"figure eight 5 m at 11.2 m/s|fast|flatness attitude_rates", {0.0168, 0.0371}},
    {"figure eight 5 m at 11.2 m/s|ideal|flatness rates", {0.0201, 0.0305}},
    {"figure eight 5 m at 11.2 m/s|fast|flatness rates", {0.0232, 0.0413}},
    {"circle 5 m at 10 m/s|ideal|flatness attitude_rates", {0.00002, 0.0001}},
    {"circle 5 m at 10 m/s|fast|flatness attitude_rates", {0.0206, 0.0373}},
    {"circle 5 m at 10 m/s|ideal|flatness rates", {0.00002, 0.0001}},
    {"circle 5 m at 10 m/s|fast|flatness rates", {0.0207, 0.0383}},
};

sim::FlightResult fly_entry(const SuiteFlight& f) {
  return flight::fly(flight::parse_config("", f.overrides, ConfigDefaults{}));
}

TEST(AggressiveSuite, FullFeedForwardMeetsTheIssueBoundsAndThePapersInterfaceDoesNot) {
  const auto flights = benchmark_suite("aggressive");
  ASSERT_EQ(flights.size(), 2u * 2u * 7u);
  std::map<std::string, double> rms;
  for (const SuiteFlight& f : flights) {
    const std::string key = f.trajectory + "|" + f.scenario + "|" + f.controller;
    const sim::FlightResult r = fly_entry(f);
    if (f.controller.rfind("flatness", 0) == 0) {
      ASSERT_FALSE(r.diverged) << key << r.message;
    }
    rms[key] = r.diverged ? 1e9 : r.summary.rms_error_m.norm3d;
    const auto m = kMeasured.find(key);
    if (m == kMeasured.end()) continue;
    // Issue bounds: attitude_rates rms 3-D <= 5 mm in ideal, <= 5 cm in the realistic scenario.
    if (f.controller == "flatness attitude_rates") {
      EXPECT_LE(r.summary.rms_error_m.norm3d, f.scenario == "ideal" ? 0.005 : 0.05) << key;
    }
    EXPECT_LE(r.summary.rms_error_m.norm3d, kRegression * std::max(m->second.rms_m, 1e-4)) << key;
    EXPECT_LE(r.summary.max_abs_error_m.norm3d, kRegression * std::max(m->second.max_m, 1e-4))
        << key;
    // The path really is the aggressive one.
    EXPECT_GE(r.summary.max_speed_mps, 9.9) << key;
    EXPECT_GE(r.summary.max_tilt_rad, 60.0 * kDegToRad) << key;
  }
  // The paper's interface keeps the attitude loop's lag: at 10 m/s it is more than ten times
  // worse than the full feed-forward, in both scenarios, on both paths.
  for (const char* path : {"figure eight 5 m at 11.2 m/s", "circle 5 m at 10 m/s"})
    for (const char* scenario : {"ideal", "fast"}) {
      const std::string p = std::string(path) + "|" + scenario + "|";
      EXPECT_GE(rms[p + "flatness attitude_yaw_rate"], 10.0 * rms[p + "flatness attitude_rates"])
          << p;
      EXPECT_GE(rms[p + "pid_ff"], 3.0 * rms[p + "flatness attitude_rates"]) << p;
    }
}

TEST(AggressiveSuite, ThrustAdaptationAbsorbsTheMismatchTheIntegratorsCannot) {
  // Scenario fast on the circle: the 5% mass and 5% thrust errors rotate with the vehicle, so
  // the NED integrators cannot learn them (measured 0.32 m rms without the adaptation).
  for (const SuiteFlight& f : benchmark_suite("aggressive")) {
    if (f.trajectory != "circle 5 m at 10 m/s" || f.scenario != "fast" ||
        f.controller != "flatness attitude_rates")
      continue;
    const std::string no_adaptation = "controller.thrust_adaptation_gain=0";
    std::vector<std::string> off = f.overrides;
    off.push_back(no_adaptation);
    const double without = flight::fly(flight::parse_config("", off)).summary.rms_error_m.norm3d;
    const double with = fly_entry(f).summary.rms_error_m.norm3d;
    EXPECT_GE(without, 0.75 * 0.32);
    EXPECT_LE(with, without / 10.0);
  }
}

TEST(AggressiveSuite, AnUnknownSuiteIsAnErrorNamingTheAllowedOnes) {
  EXPECT_TRUE(flatflight::testing::ThrowsWithMessage<ConfigError>([] { benchmark_suite("gentle"); },
                                                                  "use aggressive"));
}

}  // namespace
}  // namespace flatflight::io
