// Closed-loop acceptance: the paper's experiment in simulation, its baselines, and failure modes.

#include <gtest/gtest.h>

#include <limits>

#include "flatflight/core/errors.h"
#include "flatflight/core/tracking_controller.h"
#include "flatflight/flight/flight_config.h"
#include "flatflight/flight/flight_setup.h"
#include "flatflight/io/config.h"
#include "support/matchers.h"

namespace flatflight::sim {
namespace {

// The paper's hardware bounds (Figs. 6 and 9) and the ideal-model bound of the issue.
constexpr double kPaperConstantHeadingBound_m = 0.10;
constexpr double kPaperRotatingHeadingBound_m = 0.15;
constexpr double kIdealBound_m = 0.005;
// Regression bounds: 1.3 x what this code measured (README), so that a regression fails long
// before the paper's bounds do. The paper's method (no lead) with the default compensation of
// the scenario's 20 ms latency: scenario paper, seed 1, largest axis error 0.0270 m (east),
// rms 3-D 0.0173 m; over seeds 1-8 at most 0.0303 m (3-D) and 0.0191 m rms. Scenario ideal:
// 0.0108 m, the lag of the Euler attitude loop the paper's method ignores.
constexpr double kRegression = 1.3;
constexpr double kMeasuredPaperMaxAxis_m = 0.0270;
constexpr double kMeasuredPaperRms3d_m = 0.0173;
constexpr double kMeasuredSeedsMaxAxis_m = 0.0303;
constexpr double kMeasuredSeedsRms3d_m = 0.0191;
constexpr double kMeasuredIdealMaxAxis_m = 0.0108;
// The fast-flight stack: the quaternion attitude loop with feed-forward, the attitude_rates
// interface, thrust and torque taken ahead by the motor time constant (0.03 s) plus half the
// 10 ms command period. Scenario ideal: 0.000039 m largest axis error.
const std::vector<std::string> kFastStack = {"vehicle.attitude.type=quaternion",
                                             "controller.output=attitude_rates",
                                             "controller.thrust_lead_s=0.035"};
constexpr double kMeasuredFastStackIdealMaxAxis_m = 0.000039;

FlightResult fly(const std::vector<std::string>& overrides) {
  return flight::fly(flight::parse_config("", overrides));
}

// The flight with the fast-flight stack's settings first.
FlightResult fly_fast_stack(const std::vector<std::string>& overrides) {
  std::vector<std::string> o = kFastStack;
  o.insert(o.end(), overrides.begin(), overrides.end());
  return fly(o);
}

double max_axis(const AxisStats& a) { return std::max({a.north, a.east, a.down}); }

TEST(ClosedLoop, PaperScenarioConstantHeadingWithinPaperBound) {
  const FlightResult r = fly({"trajectory.heading=constant"});
  ASSERT_FALSE(r.diverged) << r.message;
  EXPECT_LE(max_axis(r.summary.max_abs_error_m), kPaperConstantHeadingBound_m);
  EXPECT_LE(max_axis(r.summary.max_abs_error_m), kRegression * kMeasuredPaperMaxAxis_m);
  EXPECT_LE(r.summary.rms_error_m.norm3d, kRegression * kMeasuredPaperRms3d_m);
  EXPECT_GT(r.summary.rms_error_m.norm3d, 0.0);
}

TEST(ClosedLoop, PaperScenarioRotatingHeadingWithinPaperBound) {
  const FlightResult r = fly({});
  ASSERT_FALSE(r.diverged) << r.message;
  EXPECT_LE(max_axis(r.summary.max_abs_error_m), kPaperRotatingHeadingBound_m);
  EXPECT_LE(max_axis(r.summary.max_abs_error_m), kRegression * kMeasuredPaperMaxAxis_m);
  EXPECT_LE(r.summary.rms_error_m.norm3d, kRegression * kMeasuredPaperRms3d_m);
  EXPECT_LE(r.summary.max_abs_heading_error_rad, 0.1);
  EXPECT_LE(r.summary.max_abs_heading_error_rad, kRegression * 0.0024);
}

TEST(ClosedLoop, IdealScenarioWithinFiveMillimetres) {
  for (const char* heading : {"constant", "rotating"}) {
    const std::vector<std::string> o = {"scenario=ideal",
                                        std::string("trajectory.heading=") + heading};
    const FlightResult r = fly_fast_stack(o);
    ASSERT_FALSE(r.diverged) << r.message;
    EXPECT_LE(max_axis(r.summary.max_abs_error_m), kIdealBound_m) << heading;
    EXPECT_LE(max_axis(r.summary.max_abs_error_m), kRegression * kMeasuredFastStackIdealMaxAxis_m)
        << heading;
    // The paper's interface and method: the attitude loop's lag is left in the loop.
    const FlightResult paper = fly(o);
    EXPECT_LE(max_axis(paper.summary.max_abs_error_m), kRegression * kMeasuredIdealMaxAxis_m)
        << heading;
    EXPECT_GE(max_axis(paper.summary.max_abs_error_m), 0.75 * kMeasuredIdealMaxAxis_m) << heading;
  }
}

// Largest heading error within 0.3 s of a +-pi wrap of the reference, and elsewhere.
std::pair<double, double> heading_errors_near_and_away_from_wraps(const FlightResult& r,
                                                                  int& wraps) {
  std::vector<double> wrap_times;
  for (std::size_t i = 1; i < r.log.size(); ++i)
    if (std::abs(r.log[i].x_ref(6) - r.log[i - 1].x_ref(6)) > kPi)
      wrap_times.push_back(r.log[i].t_s);
  wraps = static_cast<int>(wrap_times.size());
  double near = 0.0, away = 0.0;
  for (const LogRow& row : r.log) {
    if (row.t_s < 5.0) continue;
    bool close = false;
    for (double tw : wrap_times) close |= std::abs(row.t_s - tw) < 0.3;
    (close ? near : away) = std::max(close ? near : away, std::abs(row.error(3)));
  }
  return {near, away};
}

TEST(ClosedLoop, PaperBoundHoldsForEverySeed) {
  // The disturbances are random: the bound must not depend on one lucky seed.
  for (int seed = 1; seed <= 8; ++seed) {
    const std::string set_seed = "simulation.seed=" + std::to_string(seed);
    const FlightResult rot = fly({set_seed});
    const FlightResult con = fly({set_seed, "trajectory.heading=constant"});
    ASSERT_FALSE(rot.diverged || con.diverged) << seed;
    EXPECT_LE(max_axis(rot.summary.max_abs_error_m), kPaperRotatingHeadingBound_m) << seed;
    EXPECT_LE(max_axis(con.summary.max_abs_error_m), kPaperConstantHeadingBound_m) << seed;
    for (const FlightResult* r : {&rot, &con}) {
      EXPECT_LE(r->summary.max_abs_error_m.norm3d, kRegression * kMeasuredSeedsMaxAxis_m) << seed;
      EXPECT_LE(r->summary.rms_error_m.norm3d, kRegression * kMeasuredSeedsRms3d_m) << seed;
    }
  }
}

TEST(ClosedLoop, AnyAirframeAndAProductOfInertiaFly) {
  // The rotor count enters only through the thrust sum (the paper's eq. 8): every preset flies.
  for (const char* airframe : {"quad_plus", "quad_x", "hexa_plus", "octo_plus", "octo_x"}) {
    const FlightResult r =
        fly_fast_stack({std::string("vehicle.airframe=") + airframe, "scenario=ideal"});
    ASSERT_FALSE(r.diverged) << airframe;
    EXPECT_LE(max_axis(r.summary.max_abs_error_m), kRegression * kMeasuredFastStackIdealMaxAxis_m)
        << airframe;
  }
  const FlightResult jxz = fly_fast_stack({"vehicle.Jxz_kgm2=0.004", "scenario=ideal"});
  ASSERT_FALSE(jxz.diverged);
  EXPECT_LE(max_axis(jxz.summary.max_abs_error_m), kRegression * kMeasuredFastStackIdealMaxAxis_m);
}

TEST(ClosedLoop, DragCompensationCancelsKnownRotorDrag) {
  // Drag on, nothing else: the plant's rotor drag is 0.3 N/(m/s) horizontal, 0.1 vertical on
  // 1.5 kg; told so, the feed-forward removes nearly all the error it causes (measured with the
  // fast-flight stack 0.0176 m rms without, 0.000041 m with).
  const std::vector<std::string> drag_only = {"scenario=ideal", "environment.drag.enabled=true",
                                              "environment.drag.body_cda_m2=0"};
  std::vector<std::string> compensated = drag_only;
  compensated.push_back("controller.drag_compensation_b_per_s=[0.2, 0.2, 0.0666667]");
  const double without = fly_fast_stack(drag_only).summary.rms_error_m.norm3d;
  const double with = fly_fast_stack(compensated).summary.rms_error_m.norm3d;
  EXPECT_GT(without, 0.75 * 0.0176);
  EXPECT_LE(with, kRegression * 0.000041);
  // The quadratic airframe drag the same way: rho C_d A / (2 m) = 1.225 0.05 / 3 per metre.
  const std::vector<std::string> body_only = {"scenario=ideal", "environment.drag.enabled=true",
                                              "environment.drag.rotor_drag_b_Nspm=[0, 0, 0]"};
  std::vector<std::string> body_compensated = body_only;
  body_compensated.push_back("controller.drag_compensation_quadratic_per_m=0.0204167");
  const double body_without = fly_fast_stack(body_only).summary.rms_error_m.norm3d;
  const double body_with = fly_fast_stack(body_compensated).summary.rms_error_m.norm3d;
  EXPECT_LE(body_with, body_without / 10.0);
}

TEST(ClosedLoop, MinimumSnapWaypointPathIsFlown) {
  const std::vector<std::string> box = {"trajectory.type=waypoints", "trajectory.speed_mps=0.6",
                                        "trajectory.heading=rate",
                                        "trajectory.heading_rate_radps=0.3"};
  std::vector<std::string> ideal = box;
  ideal.push_back("scenario=ideal");
  // The path counted whole (the default for a planned path): 0.00094 m measured; from the
  // earlier default's settling start, a quarter of the 12.5 s flight, 0.0004 m.
  const FlightResult r = fly_fast_stack(ideal);
  ASSERT_FALSE(r.diverged) << r.message;
  EXPECT_EQ(r.summary.metrics_start_s, 0.0);
  EXPECT_LE(max_axis(r.summary.max_abs_error_m), kIdealBound_m);
  EXPECT_LE(max_axis(r.summary.max_abs_error_m), kRegression * 0.00094);
  ideal.push_back("simulation.metrics_start_s=3.125");
  EXPECT_LE(max_axis(fly_fast_stack(ideal).summary.max_abs_error_m), kRegression * 0.0004);
  const FlightResult p = fly(box);
  ASSERT_FALSE(p.diverged) << p.message;
  EXPECT_LE(max_axis(p.summary.max_abs_error_m), kPaperRotatingHeadingBound_m);
  // Too fast for a 35 deg tilt limit: refused before the flight.
  EXPECT_TRUE(flatflight::testing::ThrowsWithMessage<InfeasibleTrajectoryError>(
      [] {
        fly({"trajectory.type=waypoints", "trajectory.speed_mps=3"});
      },
      "vehicle.max_tilt_deg"));
}

TEST(ClosedLoop, TheRectangleWithStopsIsFlownWithinFiveCentimetres) {
  // 2 m x 1 m at 1.5 m altitude, a stop at every corner, 0.5 m/s (issue bound 0.05 m; measured
  // 0.0305 m in scenario paper with the fast-flight stack told the rotor drag, from the 4.25 s
  // settling start on; the paper's interface without a lead lags behind the stops'
  // accelerations, 0.109 m). Counted from t = 0, the default for a path, 0.105 m: the start's
  // sag while the integrator learns the 5% heavier plant.
  const std::string rect =
      "trajectory.waypoints_ned_m=[{position_ned_m: [0, 0, -1.5], stop: true}, "
      "{position_ned_m: [2, 0, -1.5], stop: true}, {position_ned_m: [2, 1, -1.5], stop: true}, "
      "{position_ned_m: [0, 1, -1.5], stop: true}, {position_ned_m: [0, 0, -1.5], stop: true}]";
  const FlightResult p =
      fly_fast_stack({"trajectory.type=waypoints", rect,
                      "controller.drag_compensation_b_per_s=[0.2, 0.2, 0.0666667]",
                      "simulation.metrics_start_s=4.25"});
  ASSERT_FALSE(p.diverged) << p.message;
  EXPECT_LE(p.summary.max_abs_error_m.norm3d, 0.05);
  EXPECT_LE(p.summary.max_abs_error_m.norm3d, kRegression * 0.0305);
  EXPECT_LE(p.summary.saturated_fraction, 0.0);
  EXPECT_LE(p.summary.max_abs_error_whole_flight_m.norm3d, kRegression * 0.105);
}

TEST(ClosedLoop, ThePlannedRectangleOfConfigRectangleYamlIsFlownWithinFiveCentimetres) {
  // config/rectangle.yaml: the stops of the test above, segment times chosen by the planner to
  // 1 m/s and 1.5 m/s^2 (16.1 s instead of 12 s at 0.5 m/s). Measured 0.0369 m max from the
  // settling start on with the default controller; peak speed 1.003 m/s flown.
  const std::string rect =
      "trajectory.waypoints_ned_m=[{position_ned_m: [0, 0, -1.5], stop: true}, "
      "{position_ned_m: [2, 0, -1.5], stop: true}, {position_ned_m: [2, 1, -1.5], stop: true}, "
      "{position_ned_m: [0, 1, -1.5], stop: true}, {position_ned_m: [0, 0, -1.5], stop: true}]";
  const FlightResult p = fly({"trajectory.type=waypoints", rect,
                              "trajectory.time_allocation=fastest", "trajectory.max_speed_mps=1.0",
                              "trajectory.max_accel_mps2=1.5", "simulation.metrics_start_s=5"});
  ASSERT_FALSE(p.diverged) << p.message;
  EXPECT_LE(p.summary.max_abs_error_m.norm3d, 0.05);
  EXPECT_LE(p.summary.max_abs_error_m.norm3d, kRegression * 0.0369);
  EXPECT_LE(p.summary.saturated_fraction, 0.0);
  // The reference never leaves the edges (a stop at every corner makes each edge straight).
  for (const auto& row : p.log) {
    const Vec3 r = row.x_ref.head<3>();
    const double off_edge = std::min(std::min(std::abs(r.x()), std::abs(r.x() - 2.0)),
                                     std::min(std::abs(r.y()), std::abs(r.y() - 1.0)));
    EXPECT_LE(off_edge, 1e-9);
  }
}

TEST(ClosedLoop, LatencyCompensationRemovesTheErrorOfAPureDelay) {
  // Scenario ideal plus a 40 ms motion-capture delay and nothing else, fast-flight stack: the
  // delay alone costs 0.0375 m (max, measured); predicting over it brings the flight back to
  // the ideal one (0.00006 m), while the delay itself stays in the loop.
  const std::vector<std::string> delayed = {"scenario=ideal",
                                            "environment.motion_capture.enabled=true",
                                            "environment.motion_capture.position_sigma_m=0",
                                            "environment.motion_capture.velocity_sigma_mps=0",
                                            "environment.motion_capture.attitude_sigma_rad=0",
                                            "environment.motion_capture.latency_s=0.04",
                                            "controller.latency_compensation_s=0"};
  const FlightResult late = fly_fast_stack(delayed);
  std::vector<std::string> compensated = delayed;
  compensated.push_back("controller.latency_compensation_s=0.04");
  const FlightResult fixed = fly_fast_stack(compensated);
  ASSERT_FALSE(late.diverged || fixed.diverged);
  EXPECT_GE(late.summary.max_abs_error_m.norm3d, 0.8 * 0.0375);
  EXPECT_LE(fixed.summary.max_abs_error_m.norm3d, kRegression * 0.00006);
  EXPECT_LE(fixed.summary.max_abs_error_m.norm3d, 0.05 * late.summary.max_abs_error_m.norm3d);
}

TEST(ClosedLoop, TheWholeFlightMaximaShowTheStartTransientTheSettledStatisticsLeaveOut) {
  // A 3 m/s wind from the start: the integrator needs a few seconds to learn it, so the error
  // peaks before the 5 s settling start (measured 0.1686 m from t = 0, 0.0362 m after).
  const FlightResult r = fly({"environment.wind.mean_ned_mps=[3, 0, 0]"});
  ASSERT_FALSE(r.diverged) << r.message;
  const auto& s = r.summary;
  EXPECT_EQ(s.metrics_start_s, 5.0);
  EXPECT_GT(s.max_abs_error_whole_flight_m.norm3d, 3.0 * s.max_abs_error_m.norm3d);
  EXPECT_GE(s.max_abs_error_whole_flight_m.norm3d, 0.8 * 0.1686);
  EXPECT_LE(s.max_abs_error_whole_flight_m.norm3d, kRegression * 0.1686);
  EXPECT_GE(s.max_abs_error_whole_flight_m.norm3d, s.max_abs_error_m.norm3d);
  EXPECT_GE(s.max_abs_error_whole_flight_m.north, s.max_abs_error_m.north);
}

TEST(ClosedLoop, HeadingTrackedThroughManyTurnsWithoutSpikeAtTheWrap) {
  // 1.2 rad/s for 60 s: more than 11 full turns, crossing +-pi 11 times.
  const std::vector<std::string> spin = {"trajectory.type=hover", "trajectory.heading=rate",
                                         "trajectory.heading_rate_radps=1.2",
                                         "simulation.duration_s=60"};
  std::vector<std::string> ideal = spin;
  ideal.push_back("scenario=ideal");
  const FlightResult r = fly(ideal);
  ASSERT_FALSE(r.diverged) << r.message;
  int wraps = 0;
  const auto [near, away] = heading_errors_near_and_away_from_wraps(r, wraps);
  EXPECT_GE(wraps, 10);
  EXPECT_LE(std::max(near, away), 1e-3);
  EXPECT_LE(max_axis(r.summary.max_abs_error_m), kIdealBound_m);
  // With noise and disturbances: no larger error at the wraps than between them.
  const FlightResult p = fly(spin);
  ASSERT_FALSE(p.diverged) << p.message;
  const auto [near_p, away_p] = heading_errors_near_and_away_from_wraps(p, wraps);
  EXPECT_LE(near_p, 1.5 * away_p + 1e-3);
  EXPECT_LE(std::max(near_p, away_p), 0.05);
}

// The README's comparison table (scenario paper, rotating heading, seed 1), rms 3-D [m]. Each
// controller stays within [0.75, 1.3] x what was measured, so the table stays true.
struct BaselineCase {
  const char* type;
  double paper_rms_m;
  double ideal_rms_m;
};
constexpr BaselineCase kBaselines[] = {
    {"flatness", 0.0173, 0.0075}, {"lqr_no_ff", 0.0865, 0.0743}, {"pid", 0.0234, 0.0203},
    {"pid_ff", 0.0050, 0.0020},   {"se3", 0.0050, 0.0020},
};

TEST(ClosedLoop, EveryBaselineFliesAsTheReadmeTableSays) {
  for (const BaselineCase& b : kBaselines) {
    const std::string type = std::string("controller.type=") + b.type;
    const FlightResult paper = fly({type});
    const FlightResult ideal = fly({type, "scenario=ideal"});
    ASSERT_FALSE(paper.diverged || ideal.diverged) << b.type;
    EXPECT_LE(paper.summary.rms_error_m.norm3d, kRegression * b.paper_rms_m) << b.type;
    EXPECT_GE(paper.summary.rms_error_m.norm3d, 0.75 * b.paper_rms_m) << b.type;
    EXPECT_LE(ideal.summary.rms_error_m.norm3d, kRegression * b.ideal_rms_m) << b.type;
    EXPECT_GE(ideal.summary.rms_error_m.norm3d, 0.75 * b.ideal_rms_m) << b.type;
  }
}

TEST(ClosedLoop, BaselinesDifferWherePhysicsSaysTheyMust) {
  // Without the acceleration feed-forward the error is several times larger, whatever the
  // scenario: the feedback alone must supply the 0.3-0.5 m/s^2 the figure eight needs.
  const double flat = fly({}).summary.rms_error_m.norm3d;
  EXPECT_GE(fly({"controller.type=lqr_no_ff"}).summary.rms_error_m.norm3d, 4.0 * flat);
  const double pid = fly({"controller.type=pid"}).summary.rms_error_m.norm3d;
  const double pid_ff = fly({"controller.type=pid_ff"}).summary.rms_error_m.norm3d;
  EXPECT_GE(pid, 2.0 * pid_ff);
  // Through the paper's interface the feedback gains decide: pid_ff's 2.5 rad/s triple pole
  // beats the LQR's slower poles, with the disturbances and without them.
  EXPECT_LT(pid_ff, flat);
  const double pid_ff_ideal =
      fly({"controller.type=pid_ff", "scenario=ideal"}).summary.rms_error_m.norm3d;
  EXPECT_LT(pid_ff_ideal, fly({"scenario=ideal"}).summary.rms_error_m.norm3d);
  // With the full feed-forward through the fast-flight stack the inner loop's lag is gone:
  // without disturbances flatness is then far ahead (measured 0.00003 against 0.0020 m).
  EXPECT_LE(30.0 * fly_fast_stack({"scenario=ideal"}).summary.rms_error_m.norm3d, pid_ff_ideal);
  // The small-angle, zero-yaw map diverges once the heading turns; at zero heading and without
  // model mismatch it is the flatness controller (small tilts); with the 10% thrust deficit
  // its 1 / g instead of 1 / (thrust acceleration) over-tilts, which happens to help.
  EXPECT_TRUE(fly({"controller.type=small_angle"}).diverged);
  const std::vector<std::string> no_mismatch = {"trajectory.heading=constant",
                                                "environment.mismatch.mass_fraction=0",
                                                "environment.mismatch.kf_fraction=0"};
  std::vector<std::string> small = no_mismatch;
  small.push_back("controller.type=small_angle");
  const double f0 = fly(no_mismatch).summary.rms_error_m.norm3d;
  EXPECT_NEAR(fly(small).summary.rms_error_m.norm3d, f0, 0.03 * f0);
  const FlightResult small_const =
      fly({"controller.type=small_angle", "trajectory.heading=constant"});
  EXPECT_LE(small_const.summary.rms_error_m.norm3d, kRegression * 0.0136);
}

// Hover in scenario `ideal` with only a model mismatch: the steady down error after 20 s.
double steady_down_error(const std::vector<std::string>& extra) {
  std::vector<std::string> o = {"scenario=ideal", "trajectory.type=hover",
                                "trajectory.position_ned_m=[0, 0, -1]", "simulation.duration_s=20",
                                "simulation.metrics_start_s=15"};
  o.insert(o.end(), extra.begin(), extra.end());
  const FlightResult r = fly(o);
  EXPECT_FALSE(r.diverged) << r.message;
  return r.log.back().error(2);
}

TEST(ClosedLoop, AVehicleHeavierThanBelievedSagsDownByTheGravityDeficitOverTheGain) {
  // Integrators off: the thrust the controller gives is m_b (g + k e_d) for a believed mass
  // m_b; in equilibrium it carries m_t g, so e_d = g (m_t / m_b - 1) / k with k the LQR's
  // down-position gain. Heavier than believed (mass_fraction < 0): positive, i.e. lower.
  const double k = design_tracking_lqr(ControllerParams{}).K(2, 2);
  const std::vector<std::string> no_integrator = {"controller.integrator_limit_position=[0, 0, 0]"};
  auto with = [&](const std::string& s) {
    std::vector<std::string> o = no_integrator;
    o.push_back(s);
    return steady_down_error(o);
  };
  const double g = 9.80665;
  const double heavier = with("environment.mismatch.mass_fraction=-0.05");
  EXPECT_NEAR(heavier, g * (1.0 / 0.95 - 1.0) / k, 0.02 * g * (1.0 / 0.95 - 1.0) / k);
  EXPECT_GT(heavier, 0.05);
  const double lighter = with("environment.mismatch.mass_fraction=0.05");
  EXPECT_NEAR(lighter, g * (1.0 / 1.05 - 1.0) / k, 0.02 * std::abs(g * (1.0 / 1.05 - 1.0) / k));
  // Rotors weaker than the firmware believes (kf_fraction > 0): too little thrust, it sags.
  EXPECT_GT(with("environment.mismatch.kf_fraction=0.05"), 0.04);
}

TEST(ClosedLoop, TheIntegratorRemovesAConstantDisturbance) {
  // The same 5% heavier vehicle with the integrators on: the sag is gone after 20 s, and a
  // constant 2 m/s wind with rotor drag (a steady horizontal force) leaves no error either.
  EXPECT_LE(std::abs(steady_down_error({"environment.mismatch.mass_fraction=-0.05"})), 1e-3);
  const FlightResult r = fly(
      {"scenario=ideal", "trajectory.type=hover", "trajectory.position_ned_m=[0, 0, -1]",
       "simulation.duration_s=30", "environment.drag.enabled=true", "environment.wind.enabled=true",
       "environment.wind.mean_ned_mps=[2, 0, 0]", "environment.wind.gust_sigma_mps=0"});
  ASSERT_FALSE(r.diverged) << r.message;
  EXPECT_LE(r.log.back().error.head<3>().norm(), 1e-3);
  // It was a real disturbance: early on the wind pushed the vehicle downwind (north).
  double early_north = 0.0;
  for (const LogRow& row : r.log)
    if (row.t_s < 5.0) early_north = std::max(early_north, row.error(0));
  EXPECT_GT(early_north, 0.01);
}

TEST(ClosedLoop, SameSeedSameNumbersOtherSeedOtherNumbers) {
  const FlightResult a = fly({}), b = fly({});
  ASSERT_EQ(a.log.size(), b.log.size());
  for (std::size_t i = 0; i < a.log.size(); ++i) ASSERT_EQ(a.log[i].x, b.log[i].x);
  const FlightResult c = fly({"simulation.seed=2"});
  EXPECT_NE(a.summary.rms_error_m.norm3d, c.summary.rms_error_m.norm3d);
}

TEST(ClosedLoop, InfeasibleTrajectoryIsRefusedUnlessForced) {
  EXPECT_TRUE(flatflight::testing::ThrowsWithMessage<InfeasibleTrajectoryError>(
      [] { fly({"trajectory.lap_s=4"}); }, "(trajectory.lap_s=5.1, or larger limits"));
  // Forced: it flies, saturating (measured: it completes, 41% of the steps saturated).
  const FlightResult r = fly({"trajectory.lap_s=4", "simulation.force=true"});
  EXPECT_FALSE(r.diverged) << r.message;
  EXPECT_GT(r.summary.saturated_fraction, 0.3);
}

// A controller that breaks its contract (it emits NaN): the simulator must stop with a
// message that says so, not "position error -nan m", before the NaN reaches the vehicle.
class NanController final : public PositionController {
 public:
  ControlOutput step(double, const ControlState&) override {
    ControlOutput out;
    out.command.thrust_N = std::numeric_limits<double>::quiet_NaN();
    return out;
  }
  void reset() override {}
};

TEST(ClosedLoop, ANonFiniteStateStopsTheFlightWithAClearMessage) {
  const io::Config c = flight::parse_config("", {"scenario=ideal"});
  const auto traj = io::make_trajectory(c.trajectory);
  NanController nan;
  const FlightResult r = Simulator(c.vehicle, c.scenario, c.simulation).run(nan, *traj);
  ASSERT_TRUE(r.diverged);
  EXPECT_NE(r.message.find("the controller's output is not finite (its command has NaN or Inf)"),
            std::string::npos)
      << r.message;
  EXPECT_EQ(r.message.find("nan m"), std::string::npos) << r.message;
  ASSERT_FALSE(r.log.empty());
  EXPECT_TRUE(r.log.back().x.allFinite());  // the vehicle never flew it
}

TEST(ClosedLoop, ANonFiniteCommandOrReferenceFromAControllerStopsTheFlightAsDiverged) {
  // A controller of one's own that sends a NaN attitude (or a NaN reference for the errors):
  // not flown, not counted as a perfect flight, but stopped with the reason.
  const io::Config c = flight::parse_config("", {"scenario=ideal"});
  const Simulator simulator(c.vehicle, c.scenario, c.simulation);
  const auto trajectory = io::make_trajectory(c.trajectory);
  for (int which = 0; which < 2; ++which) {
    FlightSession s(simulator, *trajectory);
    ControlOutput out;
    out.command.thrust_N = c.vehicle.body.mass_kg * c.vehicle.body.gravity_mps2;
    out.x_ref = reference_state(trajectory->sample(0.0));
    for (int i = 0; i < 10; ++i) s.step(out);
    if (which == 0)
      out.command.q_ib.coeffs()(0) = std::numeric_limits<double>::quiet_NaN();
    else
      out.x_ref(1) = std::numeric_limits<double>::quiet_NaN();
    s.step(out);
    EXPECT_TRUE(s.done());
    const FlightResult r = s.finish();
    EXPECT_TRUE(r.diverged);
    EXPECT_NE(r.message.find(which == 0 ? "its command has NaN" : "its reference x_ref has NaN"),
              std::string::npos)
        << r.message;
    EXPECT_TRUE(std::isfinite(r.summary.rms_error_m.norm3d));
  }
}

TEST(ClosedLoop, DivergingFlightStopsWithAMessageAndKeepsItsLog) {
  const FlightResult r =
      fly({"trajectory.lap_s=2.5", "simulation.force=true", "simulation.divergence_limit_m=0.5"});
  ASSERT_TRUE(r.diverged);
  EXPECT_NE(r.message.find("divergence_limit_m"), std::string::npos);
  EXPECT_FALSE(r.log.empty());
  EXPECT_LT(r.log.back().t_s, 5.0);
}

}  // namespace
}  // namespace flatflight::sim

namespace flatflight::sim {
namespace {

TEST(Summary, CountsOnlyRowsFromTheMetricsStart) {
  std::vector<LogRow> log(4);
  const double thrust[] = {50.0, 10.0, 12.0, 11.0};
  for (int i = 0; i < 4; ++i) {
    log[i].t_s = i;
    log[i].command.thrust_N = thrust[i];
    log[i].error << (i == 0 ? 9.0 : 0.1), 0.0, 0.0, 0.0;
  }
  const FlightSummary s = summarize(log, 1.0);
  EXPECT_EQ(s.samples, 3u);
  EXPECT_EQ(s.thrust_min_N, 10.0);
  EXPECT_EQ(s.thrust_max_N, 12.0);
  EXPECT_NEAR(s.rms_error_m.north, 0.1, 1e-15);
  EXPECT_NEAR(s.max_abs_error_m.norm3d, 0.1, 1e-15);
}

}  // namespace
}  // namespace flatflight::sim

namespace flatflight::sim {
namespace {

TEST(FlightSessionGround, AVehicleWithoutThrustRestsLevelOnTheGroundAndLiftsOffWithIt) {
  const io::Config c = flight::parse_config("", {"scenario=ideal"});
  const Simulator simulator(c.vehicle, c.scenario, c.simulation);
  HoverParams hp;
  hp.p_ned_m = Vec3(1.0, 2.0, 0.0);
  hp.heading.psi0_rad = 0.7;
  const Hover spawn(hp);
  FlightSession s(simulator, spawn);
  s.set_ground(0.0);
  s.set_logging(false);
  ControlOutput idle;
  idle.command.thrust_N = 0.0;
  idle.command.roll_rad = 0.3;  // a tilt asked of a vehicle on the ground leaves it level
  for (int i = 0; i < 100; ++i) s.step(idle);
  EXPECT_TRUE(s.on_ground());
  EXPECT_NEAR(s.true_p_ned_m().z(), 0.0, 1e-12);
  EXPECT_LT((s.true_p_ned_m().head<2>() - Vec3(1.0, 2.0, 0.0).head<2>()).norm(), 1e-12);
  const EulerAngles e = euler_from_rotation(s.true_q_ib().toRotationMatrix());
  EXPECT_NEAR(e.roll_rad, 0.0, 1e-12);
  EXPECT_NEAR(e.yaw_rad, 0.7, 1e-9);
  // Thrust above the weight lifts it: up is -down in NED.
  ControlOutput climb;
  climb.command.thrust_N = 1.3 * c.vehicle.body.mass_kg * c.vehicle.body.gravity_mps2;
  for (int i = 0; i < 100; ++i) s.step(climb);
  EXPECT_FALSE(s.on_ground());
  EXPECT_LT(s.true_p_ned_m().z(), -0.05);
  EXPECT_LT(s.true_v_ned_mps().z(), 0.0);
  EXPECT_TRUE(s.finish().log.empty());
}

}  // namespace
}  // namespace flatflight::sim
