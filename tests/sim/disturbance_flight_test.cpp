// Flights with the online disturbance estimation (controller.disturbance): the racer on the
// aggressive suite's paths in scenario unknown (rotor aerodynamics it was not told, 10% heavier
// than believed), and the estimation's effect where the vehicle is known.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "flatflight/core/tracking_controller.h"
#include "flatflight/flight/flight_config.h"
#include "flatflight/flight/flight_setup.h"
#include "flatflight/io/config.h"
#include "flatflight/sim/attitude_controller.h"
#include "support/source_file.h"

namespace flatflight::sim {
namespace {

// The aggressive suite's vehicle (config/suites/aggressive.yaml) and its two paths.
const std::vector<std::string> kRacer = {
    "vehicle.preset=racer_5in", "vehicle.attitude.type=quaternion",
    "controller.thrust_lead_s=0.025", "controller.rates_tilt_gain_per_s=15",
    "controller.output=attitude_rates"};
const std::vector<std::string> kEight = {"trajectory.type=figure_eight", "trajectory.alpha_m=5",
                                         "trajectory.beta_m=5", "trajectory.gamma_m=0",
                                         "trajectory.lap_s=6.2832"};
const std::vector<std::string> kCircle = {"trajectory.type=circle", "trajectory.radius_m=5",
                                          "trajectory.period_s=3.1416"};
// The issue's bounds for the told-nothing scenario, and 1.3 x what this code measured.
constexpr double kIssueRms_m = 0.05, kIssueMax_m = 0.10, kFlightRegression = 1.3;

FlightSummary fly(std::vector<std::string> a, const std::vector<std::string>& b,
                  const std::vector<std::string>& c = {}) {
  a.insert(a.end(), b.begin(), b.end());
  a.insert(a.end(), c.begin(), c.end());
  return flight::fly(flight::parse_config("", a)).summary;
}

struct Case {
  const char* name;
  const std::vector<std::string>* path;
  double rms_m, max_m;  // measured with estimation
  double untold_rms_m;  // measured without
};

TEST(DisturbanceFlight, TheToldNothingRacerFliesTheAggressiveSuiteWithinFiveCentimetres) {
  // Measured: figure eight 0.0368 rms / 0.0810 max (0.671 m rms without estimation), circle
  // 0.0170 / 0.0278 (0.790 m without): the estimation removes 95-98% of the error. (At 20 rad/s,
  // before the bandwidth kept its margin for the delay, 0.0214 / 0.0477 and 0.0155 / 0.0309.)
  for (const Case& k : {Case{"eight", &kEight, 0.0368, 0.0810, 0.671},
                        Case{"circle", &kCircle, 0.0170, 0.0278, 0.790}}) {
    SCOPED_TRACE(k.name);
    const FlightSummary with =
        fly(kRacer, *k.path, {"scenario=unknown", "controller.disturbance.enabled=true"});
    EXPECT_LE(with.rms_error_m.norm3d, std::min(kIssueRms_m, kFlightRegression * k.rms_m));
    EXPECT_LE(with.max_abs_error_m.norm3d, std::min(kIssueMax_m, kFlightRegression * k.max_m));
    const FlightSummary without = fly(kRacer, *k.path, {"scenario=unknown"});
    EXPECT_GE(without.rms_error_m.norm3d, 0.8 * k.untold_rms_m);
  }
}

TEST(DisturbanceFlight, TheLinearDragItWasToldIsNotCountedTwice) {
  // Scenario fast (the linear drag), told the drag as the suite tells it: estimation on top
  // estimates only what is left. Measured: told 0.0168 m rms, told + estimated 0.0103 (counted
  // twice, before the observer took the told drag as known, 0.29).
  const std::vector<std::string> told = {
      "scenario=fast", "controller.drag_compensation_b_per_s=[0.1875, 0.1875, 0.0625]",
      "controller.drag_compensation_quadratic_per_m=0.00765625",
      "controller.thrust_adaptation_gain=10"};
  const double alone = fly(kRacer, kEight, told).rms_error_m.norm3d;
  std::vector<std::string> both = told;
  both.push_back("controller.disturbance.enabled=true");
  const double with = fly(kRacer, kEight, both).rms_error_m.norm3d;
  EXPECT_LE(alone, kFlightRegression * 0.0168);
  EXPECT_LE(with, kFlightRegression * 0.0103);
  EXPECT_LE(with, alone);
}

TEST(DisturbanceFlight, WhereNothingIsUnknownItCostsAtMostATenth) {
  // Scenario ideal, the fast-flight stack: 0.0017 m rms without, 0.0018 with (the estimate's
  // own noise and lag); the issue allows 1.1 x.
  const double off = fly(kRacer, kEight, {"scenario=ideal"}).rms_error_m.norm3d;
  const double on = fly(kRacer, kEight, {"scenario=ideal", "controller.disturbance.enabled=true"})
                        .rms_error_m.norm3d;
  EXPECT_LE(on, 1.1 * off);
}

TEST(DisturbanceFlight, ThePapersExperimentHalvesItsError) {
  // The paper's configuration (hexacopter, attitude_yaw_rate, scenario paper): 0.0173 m rms,
  // 0.0086 with the estimation (derived: 10 rad/s = 0.5 / (20 ms latency + 30 ms lag), below
  // 0.8 of the 15 rad/s attitude loop; 0.03 s lag).
  const io::Config off = flight::parse_config("", {});
  EXPECT_FALSE(off.controller.lqr.disturbance.enabled);  // off in the paper's configuration
  const io::Config on = flight::parse_config("", {"controller.disturbance.enabled=true"});
  EXPECT_DOUBLE_EQ(on.controller.lqr.disturbance.bandwidth_radps, 0.5 / (0.02 + 0.03));
  EXPECT_DOUBLE_EQ(on.controller.lqr.disturbance.thrust_lag_s, 0.03);
  EXPECT_LE(flight::fly(on).summary.rms_error_m.norm3d, kFlightRegression * 0.0086);
  EXPECT_GE(flight::fly(off).summary.rms_error_m.norm3d, 0.0173 * 0.95);
}

TEST(DisturbanceFlight, TheDerivedBandwidthLeavesMarginForALatencyLongerThanTold) {
  // config/racer_course.yaml (12 m/s, scenario fast, estimating): the world's latency 2 ms
  // longer than the 20 ms the controller predicts over. The derived bandwidth,
  // 0.5 / (20 ms + 20 ms) = 12.5 rad/s, below the attitude loop's 0.8 x 25 = 20: 0.0047 m rms
  // over the course as told, 0.0160 at 2 ms more. At 20 rad/s the observer's loop rings there:
  // 0.0047 as told, 0.0236 at 2 ms more (the rest of the growth is the prediction's, 2 ms x
  // 12 m/s). Measured over the path whole (from a quarter of the flight to its end, hover
  // included, it was 0.0038, 0.0121 and 0.0289).
  const std::string course = flatflight::testing::source_file("config/racer_course.yaml");
  ASSERT_FALSE(course.empty());
  const auto rms = [&](std::vector<std::string> o) {
    o.push_back("controller.latency_compensation_s=0.02");
    return flight::fly(flight::parse_config(course, o)).summary.rms_error_m.norm3d;
  };
  const io::Config derived = flight::parse_config(course, {});
  EXPECT_DOUBLE_EQ(derived.controller.lqr.disturbance.bandwidth_radps, 12.5);
  const double told = rms({});
  const double longer = rms({"environment.motion_capture.latency_s=0.022"});
  const double at_20 = rms(
      {"environment.motion_capture.latency_s=0.022", "controller.disturbance.bandwidth_radps=20"});
  EXPECT_LE(told, kFlightRegression * 0.0047);
  EXPECT_LE(longer, kFlightRegression * 0.0160);
  EXPECT_LE(longer, 0.75 * at_20);  // 0.68 measured
}

TEST(DisturbanceFlight, TheEstimateOfAHoverInWindPointsDownwind) {
  // Hovering in a 4 m/s wind from the south-west (blowing north-east) with linear drag: the air
  // pushes the vehicle north-east with R D R^T w / m; the estimate finds it, and the vehicle
  // leans into it (its thrust tilts south-west).
  const io::Config c = flight::parse_config(
      "", {"scenario=ideal", "trajectory.type=hover", "environment.drag.enabled=true",
           "environment.drag.body_cda_m2=0", "environment.wind.enabled=true",
           "environment.wind.mean_ned_mps=[2.8284271, 2.8284271, 0]",
           "controller.disturbance.enabled=true", "simulation.duration_s=6"});
  flight::StartedFlight f = flight::start_flight(c);
  auto* tracking = dynamic_cast<TrackingController*>(f.controller.get());
  ASSERT_NE(tracking, nullptr);
  ControlOutput last;
  while (!f.session->done()) {
    last = tracking->step_with_attitude(
        f.session->t_s(), f.session->measurement().x,
        euler_from_rotation(f.session->true_q_ib().toRotationMatrix()));
    f.session->step(last);
  }
  const Vec3 d = tracking->disturbance().accel_ned_mps2;
  // Level, the push is 0.3 * 4 / sqrt 2 / 1.5 north and east; leaning 0.08 rad into the wind,
  // the smaller axial drag (0.1) gives it a part up of about (0.3 - 0.1) 4 0.08 / 1.5.
  const Vec3 wind(2.8284271, 2.8284271, 0);
  const Vec3 expected = drag_force_ned(c.scenario.drag, f.session->true_v_ned_mps(), wind,
                                       f.session->true_q_ib().toRotationMatrix()) /
                        c.vehicle.body.mass_kg;
  EXPECT_NEAR(expected.x(), 0.3 * 2.8284271 / 1.5, 0.01);
  EXPECT_LT(expected.z(), -0.03);
  EXPECT_LE((d - expected).norm(), 0.02 * expected.norm())
      << d.transpose() << " against " << expected.transpose();
  EXPECT_GT(last.command.pitch_rad, 0.0);  // nose up: thrust tilts south
  EXPECT_LT(last.command.roll_rad, 0.0);   // left wing down: thrust tilts west
}

}  // namespace
}  // namespace flatflight::sim

namespace flatflight::sim {
namespace {

std::vector<double> pole_magnitudes(const ControllerParams& p) {
  const LqrResult d = design_tracking_lqr(p);
  std::vector<double> m;
  for (Eigen::Index i = 0; i < d.closed_loop_eigenvalues.size(); ++i)
    m.push_back(std::abs(d.closed_loop_eigenvalues(i)));
  std::sort(m.begin(), m.end());
  return m;
}

TEST(DerivedWeights, AutoIsTheDefaultsOnThePapersVehicleAndScalesEveryPoleElsewhere) {
  const io::Config hexa = flight::parse_config("", {"controller.weights_bandwidth_radps=auto"});
  const ControllerParams defaults;
  EXPECT_EQ(hexa.controller.lqr.q_position, defaults.q_position);  // 15 rad/s: 2 rad/s, bit for bit
  EXPECT_EQ(hexa.controller.lqr.q_position_integral, defaults.q_position_integral);
  // The racer's 25 rad/s loop: 3.33 rad/s, every closed-loop pole 5/3 times the defaults'.
  const io::Config racer = flight::parse_config(
      "", {"vehicle.preset=racer_5in", "controller.weights_bandwidth_radps=auto"});
  EXPECT_NEAR(racer.controller.weights_bandwidth_radps, 2.0 * 25.0 / 15.0, 1e-12);
  const std::vector<double> a = pole_magnitudes(defaults),
                            b = pole_magnitudes(racer.controller.lqr);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(b[i] / a[i], 5.0 / 3.0, 1e-6) << i;
  // A weight given explicitly is kept; the others scale.
  const io::Config given = flight::parse_config(
      "", {"vehicle.preset=racer_5in", "controller.weights_bandwidth_radps=auto",
           "controller.q_position=[16, 16, 25]"});
  EXPECT_EQ(given.controller.lqr.q_position, defaults.q_position);
  EXPECT_NEAR(given.controller.lqr.q_velocity.x(), 2.0 * 25.0 / 9.0, 1e-12);
  // The thrust lead derived the same way: the racer's 20 ms motors and half its 10 ms period.
  const io::Config lead =
      flight::parse_config("", {"vehicle.preset=racer_5in", "controller.thrust_lead_s=auto"});
  EXPECT_NEAR(lead.controller.lqr.thrust_lead_s, 0.025, 1e-15);
  // The rates interface's lead: the motors' 20 ms and 1 / the rate gain of the racer's attitude
  // loop as designed (sim::design_attitude_gains); the link's hover estimator takes the motors'
  // lag and the latency the controller is told.
  const io::Config rates = flight::parse_config(
      "", {"vehicle.preset=racer_5in", "vehicle.attitude.type=quaternion", "scenario=fast",
           "controller.output=rates", "controller.rates_lead_s=auto"});
  const sim::AttitudeGains g =
      sim::design_attitude_gains(rates.vehicle.attitude, rates.vehicle.airframe.motor_tau_s);
  ASSERT_TRUE(g.ok);
  EXPECT_NEAR(rates.controller.lqr.rates_lead_s, 0.02 + 1.0 / g.k_rate, 1e-15);
  EXPECT_GT(rates.controller.lqr.rates_lead_s, 0.03);
  EXPECT_DOUBLE_EQ(rates.link.thrust_lag_s, 0.02);
  EXPECT_DOUBLE_EQ(rates.link.state_delay_s, 0.02);
  EXPECT_DOUBLE_EQ(lead.controller.lqr.rates_lead_s, 0.0);  // off unless asked
  // Its dump flies the same weights again (every key explicit: nothing scaled twice).
  const io::Config again = flight::parse_config(io::dump_config(racer), {});
  EXPECT_EQ(again.controller.lqr.q_position, racer.controller.lqr.q_position);
}

TEST(DerivedWeights, OnTheRacerTheyHalveTheErrorOfATellNothingFlight) {
  // Scenario fast, told nothing, the aggressive eight: 0.424 m rms with the hexacopter's
  // weights, 0.176 with the racer's derived ones (and in scenario ideal 0.0017 -> 0.0010).
  const double hexa = fly(kRacer, kEight, {"scenario=fast"}).rms_error_m.norm3d;
  const double own =
      fly(kRacer, kEight, {"scenario=fast", "controller.weights_bandwidth_radps=auto"})
          .rms_error_m.norm3d;
  EXPECT_GE(hexa, 0.9 * 0.424);
  EXPECT_LE(own, kFlightRegression * 0.176);
}

}  // namespace
}  // namespace flatflight::sim
