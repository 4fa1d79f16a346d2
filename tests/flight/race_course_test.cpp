// A user's race course (config/race_room.yaml: a 0.65 kg 5-inch quad, six gates in a 10 m x 6 m
// hall, fastest, corridor 0.3 m, heading along the path, yaw rate up to 15 rad/s): planned with
// the rotors' limits it is flown with every rotor inside its range; planned as before, with the
// collective thrust, tilt and yaw rate only, it passed the check and could not be flown.

#include <gtest/gtest.h>

#include <algorithm>

#include "flatflight/core/feasibility.h"
#include "flatflight/flight/flight_config.h"
#include "flatflight/flight/flight_setup.h"
#include "flatflight/io/config.h"
#include "flatflight/planning/min_snap_trajectory.h"
#include "support/source_file.h"

namespace flatflight::flight {
namespace {

double duration(const io::Config& c) {
  double s = 0.0;
  for (double t : c.trajectory.waypoints.segment_s) s += t;
  return s;
}

struct RotorRange {
  double slowest = 1e300, fastest = -1e300;
};
RotorRange rotor_range(const sim::FlightResult& r) {
  RotorRange out;
  for (const LogRow& row : r.log) {
    out.slowest = std::min(out.slowest, row.rotor_speed_radps.minCoeff());
    out.fastest = std::max(out.fastest, row.rotor_speed_radps.maxCoeff());
  }
  return out;
}

TEST(RaceCourse, PlannedAtTheRotorsItIsFlownInsideTheirRangeAndTheCorridor) {
  const std::string course = testing::source_file("config/race_room.yaml");
  ASSERT_FALSE(course.empty());
  const io::Config parsed = io::parse_config(course, {});
  const Belief belief = simulated_belief(parsed);
  ASSERT_TRUE(belief.vehicle.rotors.known());
  io::Config at_rotors = parsed;
  plan(at_rotors, belief);

  // As planned before the rotors were checked: thrust, tilt and yaw rate alone.
  Belief blind = belief;
  blind.vehicle.rotors = RotorLimits{};
  io::Config thrust_tilt = parsed;
  plan(thrust_tilt, blind);
  // Measured: 19.46 s against 8.27 s; the old plan asks a rotor to turn slower than idle
  // (the yaw torque of the turns at the gates) and the check now says so.
  EXPECT_GT(duration(at_rotors), 2.0 * duration(thrust_tilt));
  const MinSnapTrajectory old_path(thrust_tilt.trajectory.waypoints);
  const FeasibilityReport old_report = feasibility_report(
      old_path, belief.vehicle, 0.0, old_path.period_s(), 0.001, thrust_tilt.trajectory.limits);
  EXPECT_FALSE(old_report.feasible());
  EXPECT_NE(old_report.summary().find("rotor (slowest)"), std::string::npos)
      << old_report.summary();

  const double min_speed = parsed.vehicle.airframe.min_speed_radps;
  const double max_speed = parsed.vehicle.airframe.max_speed_radps;
  const sim::FlightResult flown = fly(at_rotors);
  ASSERT_FALSE(flown.diverged) << flown.message;
  const RotorRange r = rotor_range(flown);
  // Measured: rotors 596 .. 1591 rad/s (300 .. 3000 allowed), heading error 0.041 rad, 3-D
  // error 4.6 mm at most after the start (10 mm from t = 0), the mixer never saturated.
  EXPECT_GT(r.slowest, min_speed);
  EXPECT_LT(r.fastest, max_speed);
  EXPECT_LE(flown.summary.max_abs_heading_error_rad, 0.1);  // the bound
  EXPECT_LE(flown.summary.max_abs_heading_error_rad, 1.3 * 0.041);
  EXPECT_LE(flown.summary.max_abs_error_whole_flight_m.norm3d, 0.3);
  EXPECT_LE(flown.summary.max_abs_error_whole_flight_m.norm3d, 1.3 * 0.0100);
  EXPECT_EQ(flown.summary.saturated_fraction, 0.0);

  // The old plan flown anyway (measured: a rotor held at idle, the mixer saturated on 1.8% of
  // the steps, giving up yaw first, and the heading 0.88 rad off).
  io::Config forced = thrust_tilt;
  forced.simulation.force = true;
  const sim::FlightResult old_flown = fly(forced);
  const RotorRange old_r = rotor_range(old_flown);
  EXPECT_GT(old_flown.summary.saturated_fraction, 0.0);
  EXPECT_LE(old_r.slowest, min_speed + 5.0) << "the motors lag their commands, clamped at idle";
  EXPECT_GT(old_flown.summary.max_abs_heading_error_rad, 0.5);
}

}  // namespace
}  // namespace flatflight::flight
