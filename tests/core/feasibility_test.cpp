#include "flatflight/core/feasibility.h"

#include <algorithm>
#include <cmath>

#include "flatflight/core/cancellation.h"
#include "flatflight/core/errors.h"
#include "flatflight/core/full_flatness_map.h"
#include "flatflight/core/trajectories.h"
#include "flatflight/sim/simulator.h"
#include "support/matchers.h"

namespace flatflight {
namespace {

TEST(Feasibility, PaperFigureEightIsFeasible) {
  const FigureEight f{FigureEightParams{}};
  EXPECT_FALSE(find_infeasibility(f, VehicleParams{}, 0.0, 30.0, 0.01).has_value());
}

TEST(Feasibility, ARequestedCancellationStopsTheCheckAndIsClearedAfter) {
  // What Ctrl-C does in Python: the flag, set from a signal handler, stops the check.
  const FigureEight f{FigureEightParams{}};
  request_cancel();
  EXPECT_THROW(
      feasibility_report(f, sim::default_hexacopter().controller_view({}), 0.0, 30.0, 0.01),
      Cancelled);
  clear_cancel();
  EXPECT_TRUE(feasibility_report(f, sim::default_hexacopter().controller_view({}), 0.0, 30.0, 0.01)
                  .feasible());
}

TEST(Feasibility, TooFastALapNeedsMoreThrustThanTheVehicleHas) {
  FigureEightParams p;
  p.alpha_m = p.beta_m = 0.0;
  p.lap_s = 2.0;
  p.gamma_m = -1.0;  // a hard vertical bob: climbing at up to 39 m/s^2 needs over 70 N
  const FigureEight f(p);
  const VehicleParams v;
  const auto bad = find_infeasibility(f, v, 0.0, 2.0, 0.01);
  ASSERT_TRUE(bad.has_value());
  EXPECT_EQ(bad->limit, "max_thrust_N");
  EXPECT_GT(bad->value, v.max_thrust_N);
  EXPECT_NE(bad->message().find("t = "), std::string::npos);
  EXPECT_TRUE(testing::ThrowsWithMessage<InfeasibleTrajectoryError>(
      [&] { check_feasible(f, v, 0.0, 2.0, 0.01); },
      "beyond 42 N (every rotor at vehicle.max_speed_radps)"));
}

TEST(Feasibility, TiltLimit) {
  FigureEightParams p;
  p.lap_s = 4.0;
  const auto bad = find_infeasibility(FigureEight(p), VehicleParams{}, 0.0, 4.0, 0.01);
  ASSERT_TRUE(bad.has_value());
  EXPECT_EQ(bad->limit, "max_tilt_rad");
}

TEST(Feasibility, FreeFallIsNamed) {
  // Vertical bobbing with a down acceleration of g at the crest: gamma w^2 = g.
  FigureEightParams p;
  p.alpha_m = 0.0;
  p.beta_m = 0.0;
  p.lap_s = 4.0;
  const double w = 4 * kPi / p.lap_s;
  p.gamma_m = 9.80665 / (w * w);
  const auto bad = find_infeasibility(FigureEight(p), VehicleParams{}, 0.0, 4.0, 0.001);
  ASSERT_TRUE(bad.has_value());
  EXPECT_TRUE(bad->limit == "free fall" || bad->limit == "min_thrust_N") << bad->limit;
  EXPECT_NE(bad->message().find("t = "), std::string::npos);
  VehicleParams no_floor;
  no_floor.min_thrust_N = 0.0;
  const auto ff = find_infeasibility(FigureEight(p), no_floor, 0.0, 4.0, 0.001);
  ASSERT_TRUE(ff.has_value());
  EXPECT_EQ(ff->limit, "free fall");
  EXPECT_NE(ff->message().find("zero thrust"), std::string::npos);
}

TEST(FeasibilityReport, TheCircleTiltFixIsTheAnalyticMinimumPeriod) {
  // A level circle of radius r and period P needs a tilt of atan(r w^2 / g): the shortest
  // period at the tilt limit is 2 pi sqrt(r / (g tan(max_tilt))).
  CircleParams c;
  c.radius_m = 1.0;
  c.period_s = 1.0;
  c.heading.mode = HeadingProfile::Mode::kConstant;
  const VehicleParams v;
  const FeasibilityReport r = feasibility_report(Circle(c), v, 0.0, 1.0, 0.001);
  ASSERT_FALSE(r.feasible());
  const double w = 2 * kPi, g = v.gravity_mps2;
  const auto& tilt = r.peaks[2];
  EXPECT_EQ(tilt.quantity, "tilt");
  EXPECT_EQ(tilt.unit, "deg");
  EXPECT_NEAR(tilt.peak, std::atan(w * w / g) / kDegToRad, 1e-9);
  EXPECT_NEAR(tilt.limit, 35.0, 1e-12);
  EXPECT_FALSE(tilt.within());
  const double p_min = 2 * kPi * std::sqrt(1.0 / (g * std::tan(v.max_tilt_rad)));
  EXPECT_NEAR(r.time_scale, p_min, 1e-6);
  // The fix works, and a hair less does not.
  c.period_s = r.time_scale;
  EXPECT_TRUE(feasibility_report(Circle(c), v, 0.0, c.period_s, 0.001).feasible());
  c.period_s = 0.999 * p_min;
  EXPECT_FALSE(feasibility_report(Circle(c), v, 0.0, c.period_s, 0.001).feasible());
}

TEST(FeasibilityReport, ReportsThePeakNotTheFirstViolationAndAFixThatWorks) {
  // Raising the limit to the first violation's value failed again and again; the peak does
  // not. Lap 4 s breaks the tilt and yaw-rate limits; the report's factor fixes both.
  FigureEightParams p;
  p.lap_s = 4.0;
  p.heading.mode = HeadingProfile::Mode::kRotating;
  const VehicleParams v;
  const FeasibilityReport r = feasibility_report(FigureEight(p), v, 0.0, 8.0, 0.01);
  ASSERT_FALSE(r.feasible());
  VehicleParams raised = v;
  raised.max_tilt_rad = (r.peaks[2].peak + 1e-6) * kDegToRad;
  raised.max_yaw_rate_radps = r.peaks[3].peak + 1e-6;
  EXPECT_TRUE(feasibility_report(FigureEight(p), raised, 0.0, 8.0, 0.01).feasible());
  const double k = r.time_scale;
  EXPECT_GT(k, 1.0);
  // Exact on the sampled instants; a resampled slower lap may meet the peak between them.
  FigureEightParams slower = p;
  slower.lap_s = 4.0 * k * 1.001;
  EXPECT_TRUE(feasibility_report(FigureEight(slower), v, 0.0, 2 * slower.lap_s, 0.01).feasible());
  slower.lap_s = 4.0 * k * 0.99;
  EXPECT_FALSE(feasibility_report(FigureEight(slower), v, 0.0, 2 * slower.lap_s, 0.01).feasible());
  EXPECT_NE(r.summary().find("times slower"), std::string::npos);
  EXPECT_NE(r.summary().find("beyond 35 deg (vehicle.max_tilt_deg)"), std::string::npos);
  // The speed peaks where the north swing is fastest and the east and down ones too: a quarter
  // lap in (and every half lap after), omega sqrt(alpha^2 / 4 + beta^2 + gamma^2), omega = pi.
  const QuantityPeak& speed = r.peaks[6];
  ASSERT_EQ(speed.quantity, "speed");
  EXPECT_NEAR(speed.peak, kPi * std::sqrt(0.25 + 0.75 * 0.75 + 0.25), 1e-12);
  EXPECT_NEAR(std::fmod(speed.t_s, 2.0), 1.0, 1e-9) << speed.t_s;
}

// Hovering at (0, 0, -1) while the heading spins up at a constant yaw acceleration for
// duration_s, then keeps its rate.
class YawSpinUp final : public Trajectory {
 public:
  YawSpinUp(double accel_radps2, double duration_s) : a_(accel_radps2), T_(duration_s) {}
  FlatOutput sample(double t) const override {
    FlatOutput y;
    y.t_s = t;
    y.p_ned_m = Vec3(0.0, 0.0, -1.0);
    const double u = std::clamp(t, 0.0, T_);
    y.psi_rad = 0.5 * a_ * u * u + a_ * T_ * (t - u);
    y.psi_rate_radps = a_ * u;
    y.psi_accel_radps2 = t >= 0.0 && t <= T_ ? a_ : 0.0;
    return y;
  }
  double period_s() const override { return T_; }

 private:
  double a_, T_;
};

// The rotors' signs through the believed vehicle's allocation (the default hexacopter, hexa_x):
// a rotor spinning clockwise seen from above drags the body anticlockwise, so yawing right
// (psi'' > 0, positive about body z, down) speeds up the anticlockwise rotors (spin -1); pitching
// the nose down into a northward acceleration (snap north > 0 at rest: q' < 0) speeds up the
// rear rotors (x < 0).
TEST(RotorFeasibility, TheRotorsThatMakeTheTorqueAreTheFastest) {
  const VehicleParams v = sim::default_hexacopter().controller_view({});
  ASSERT_TRUE(v.rotors.known());
  const std::vector<sim::Rotor> rotors = sim::default_hexacopter().airframe.rotors;
  FlatOutput y;
  y.psi_accel_radps2 = 2.0;
  const auto thrusts = [&](const FlatOutput& at) {
    const FullFeedForward ff = full_feed_forward(at, v.mass_kg, v.gravity_mps2, v.inertia_b_kgm2);
    return v.rotors.thrusts_N(ff.thrust_N, ff.torque_b_Nm);
  };
  const RotorVector yaw = thrusts(y);
  EXPECT_NEAR(yaw.sum(), v.mass_kg * v.gravity_mps2, 1e-9);
  for (std::size_t i = 0; i < rotors.size(); ++i)
    for (std::size_t k = 0; k < rotors.size(); ++k) {
      if (rotors[i].spin == -1 && rotors[k].spin == 1) {
        EXPECT_GT(yaw(static_cast<Eigen::Index>(i)), yaw(static_cast<Eigen::Index>(k)) + 0.5);
      }
    }
  y.psi_accel_radps2 = 0.0;
  y.s_ned_mps4 = Vec3(20.0, 0.0, 0.0);
  // q' = -x_b.s / c = -20 / g, the moment J_y q' shared as x_i J_y q' / sum(x^2) (the
  // minimum-norm allocation): the rear rotors 0.059 N up, the front ones as much down.
  const RotorVector pitch = thrusts(y);
  double sum_x2 = 0.0;
  for (const auto& r : rotors) sum_x2 += r.position_b_m.x() * r.position_b_m.x();
  const double moment = v.inertia_b_kgm2(1, 1) * -20.0 / v.gravity_mps2;
  for (std::size_t i = 0; i < rotors.size(); ++i) {
    const double x = rotors[i].position_b_m.x(), f = pitch(static_cast<Eigen::Index>(i));
    EXPECT_NEAR(f, v.mass_kg * v.gravity_mps2 / 6.0 + x * moment / sum_x2, 1e-9) << i;
    if (x < -0.1) {
      EXPECT_GT(f, v.mass_kg * v.gravity_mps2 / 6.0 + 0.05) << i;
    }
  }
}

// The rotors as the controller believes them: the scenario's mass and thrust-constant mismatch
// (the mixer's kf 10% above the plant's) give the hover speeds the firmware would command.
TEST(RotorFeasibility, TheBelievedVehicleSetsTheRotorSpeeds) {
  const sim::VehicleModel m = sim::default_hexacopter();
  sim::ModelMismatchParams mismatch;
  mismatch.mass_fraction = -0.05;
  mismatch.kf_fraction = 0.1;
  const VehicleParams v = m.controller_view(mismatch);
  const double hover_N = m.body.mass_kg * 0.95 * m.body.gravity_mps2;
  const RotorVector f = v.rotors.thrusts_N(hover_N, Vec3::Zero());
  const double kf = m.airframe.kf_N_per_radps2 * 1.1;
  for (Eigen::Index i = 0; i < f.size(); ++i)
    EXPECT_NEAR(v.rotors.speed_radps(f(i)), std::sqrt(hover_N / 6.0 / kf), 1e-9);
  EXPECT_LT(v.rotors.speed_radps(-1.0), 0.0);  // a rotor that would have to pull
}

// The hexacopter's yaw authority: 0.016 m of drag torque per newton of rotor thrust, about
// 0.2 N m with the clockwise rotors at the margin's floor (180 rad/s), 3.6 rad/s^2 for
// J_z = 0.058 kg m^2. A spin-up at 10 rad/s^2 (yaw rate 2.5 rad/s, inside its limit) passes
// thrust, tilt and yaw rate and is caught at the rotors; flown sqrt(10 / 3.6) ~ 1.7 times
// slower it fits, and not much faster than that.
TEST(RotorFeasibility, AYawSpinUpBeyondTheYawAuthorityIsCaughtAndItsFixFits) {
  const VehicleParams v = sim::default_hexacopter().controller_view({});
  const YawSpinUp fast(10.0, 0.25);
  VehicleParams blind = v;
  blind.rotors = RotorLimits{};
  EXPECT_TRUE(feasibility_report(fast, blind, 0.0, 0.25, 0.001).feasible());
  const FeasibilityReport r = feasibility_report(fast, v, 0.0, 0.25, 0.001);
  ASSERT_FALSE(r.feasible());
  EXPECT_NE(r.summary().find("rotor (slowest) needs"), std::string::npos) << r.summary();
  EXPECT_NE(r.summary().find("below 180 rad/s (vehicle.min_speed_radps plus "
                             "trajectory.rotor_margin)"),
            std::string::npos)
      << r.summary();
  const double k = r.time_scale;
  EXPECT_GT(k, 1.5);
  EXPECT_LT(k, 2.0);
  EXPECT_TRUE(feasibility_report(YawSpinUp(10.0 / (k * k * 1.001), 0.25 * k * 1.001), v, 0.0,
                                 0.25 * k * 1.001, 0.001)
                  .feasible());
  EXPECT_FALSE(feasibility_report(YawSpinUp(10.0 / (k * k * 0.99), 0.25 * k * 0.99), v, 0.0,
                                  0.25 * k * 0.99, 0.001)
                   .feasible());
  // No margin: the floor is idle (100 rad/s) and the same spin-up needs less slowing.
  PathLimits no_margin;
  no_margin.rotor_margin = 0.0;
  EXPECT_LT(feasibility_report(fast, v, 0.0, 0.25, 0.001, no_margin).time_scale, k);
}

TEST(FeasibilityReport, NoSlowerFlightHelpsAVehicleThatCannotHover) {
  VehicleParams v;
  v.mass_kg = 5.0;  // 49 N of weight, 42 N of thrust
  const FeasibilityReport r =
      feasibility_report(FigureEight(FigureEightParams{}), v, 0.0, 1.0, 0.01);
  EXPECT_FALSE(r.feasible());
  EXPECT_TRUE(std::isinf(r.time_scale));
  EXPECT_NE(r.summary().find("no slower flight fits"), std::string::npos);
}

TEST(FeasibilityCache, GivesTheReportOfItsInputsAndReusesItOnlyWhenEveryInputRepeats) {
  // The paper's eight (feasible) and the same eight at a 4 s lap (infeasible: tilt), built as
  // separate objects each time, as a campaign's flights build theirs.
  FigureEightParams fast;
  fast.lap_s = 4.0;
  const VehicleParams v;
  VehicleParams heavy = v;
  heavy.mass_kg *= 1.5;
  FeasibilityCache cache;
  const auto same_as_fresh = [&](const Trajectory& t, const VehicleParams& vehicle, double t1) {
    const FeasibilityReport want = feasibility_report(t, vehicle, 0.0, t1, 0.01);
    const FeasibilityReport& got = cache.report(t, vehicle, 0.0, t1, 0.01);
    EXPECT_EQ(got.table(), want.table());
    EXPECT_EQ(got.feasible(), want.feasible());
    EXPECT_EQ(got.time_scale, want.time_scale);
    return got.feasible();
  };
  EXPECT_TRUE(same_as_fresh(FigureEight(FigureEightParams{}), v, 30.0));
  EXPECT_EQ(cache.reused(), 0u);
  EXPECT_TRUE(same_as_fresh(FigureEight(FigureEightParams{}), v, 30.0));  // a new, equal object
  EXPECT_EQ(cache.reused(), 1u);
  // Another trajectory for the same vehicle and interval: its own (infeasible) report.
  EXPECT_FALSE(same_as_fresh(FigureEight(fast), v, 30.0));
  EXPECT_EQ(cache.reused(), 1u);
  EXPECT_FALSE(same_as_fresh(FigureEight(fast), v, 30.0));
  EXPECT_EQ(cache.reused(), 2u);
  // The same trajectory for a heavier vehicle, over a shorter interval: recomputed each.
  EXPECT_FALSE(same_as_fresh(FigureEight(fast), heavy, 30.0));
  EXPECT_FALSE(same_as_fresh(FigureEight(fast), heavy, 20.0));
  EXPECT_EQ(cache.reused(), 2u);
  // A check longer than it keeps (1500 s at 100 Hz) is computed uncached, and the next short
  // one is not mistaken for the check before it.
  EXPECT_TRUE(same_as_fresh(FigureEight(FigureEightParams{}), v, 1500.0));
  EXPECT_FALSE(same_as_fresh(FigureEight(fast), heavy, 20.0));
  EXPECT_EQ(cache.reused(), 2u);
  // check_feasible through it throws as without it.
  EXPECT_TRUE(testing::ThrowsWithMessage<InfeasibleTrajectoryError>(
      [&] { check_feasible(&cache, FigureEight(fast), v, 0.0, 30.0, 0.01); }, "tilt needs"));
  EXPECT_NO_THROW(check_feasible(&cache, FigureEight(FigureEightParams{}), v, 0.0, 30.0, 0.01));
}

// A trajectory that counts its samples and has its inner trajectory's identity, or another.
class CountedSamples final : public Trajectory {
 public:
  CountedSamples(const Trajectory& t, std::optional<std::string> identity)
      : t_(t), identity_(std::move(identity)) {}
  FlatOutput sample(double t) const override {
    ++samples;
    return t_.sample(t);
  }
  double period_s() const override { return t_.period_s(); }
  std::optional<std::string> identity() const override { return identity_; }
  mutable long samples = 0;

 private:
  const Trajectory& t_;
  std::optional<std::string> identity_;
};

// Trajectories with an identity (a campaign's, built again for each flight) are not sampled
// again for a check after one of the same identity; the report is the fresh one, for another
// vehicle too. Without an identity, or with another one, they are sampled.
TEST(FeasibilityCache, ATrajectoryOfTheKeptIdentityIsNotSampledAgain) {
  FigureEightParams brisk;
  brisk.lap_s = 5.0;
  const FigureEight a(brisk), b(brisk), paper{FigureEightParams{}};
  const VehicleParams v = sim::default_hexacopter().controller_view({});
  VehicleParams heavy = v;
  heavy.mass_kg *= 1.3;
  FeasibilityCache cache;
  // The samples the cache takes (the check's report is the fresh one's, fix included).
  const auto cached_samples = [&](const CountedSamples& t, const VehicleParams& vehicle) {
    const long before = t.samples;
    const std::string got = cache.report(t, vehicle, 0.0, 10.0, 0.01).table();
    const long taken = t.samples - before;
    EXPECT_EQ(got, feasibility_report(t, vehicle, 0.0, 10.0, 0.01).table());
    return taken;
  };
  CountedSamples first(a, a.identity()), same(b, b.identity());
  EXPECT_EQ(cached_samples(first, v), 1001);
  EXPECT_EQ(cached_samples(same, heavy), 0);
  // The paper's eight given the brisk one's identity (a wrong one): its report is the brisk
  // eight's, which shows the samples were not taken.
  CountedSamples lying(paper, a.identity());
  EXPECT_NE(cache.report(lying, heavy, 0.0, 10.0, 0.01).table(),
            feasibility_report(paper, heavy, 0.0, 10.0, 0.01).table());
  EXPECT_EQ(lying.samples, 0);
  CountedSamples none(b, std::nullopt), other(paper, paper.identity());
  EXPECT_EQ(cached_samples(none, v), 1001);
  EXPECT_EQ(cached_samples(other, v), 1001);
}

// A campaign's draws: one trajectory checked for many vehicles through one cache, which keeps
// what depends on the gravity alone. Every peak, time and fix is the fresh report's to the bit,
// for heavier, lighter, stiffer, weaker vehicles, feasible or not (the 5 s lap breaks limits
// for some of them), and a repeat of the same vehicle is reused.
TEST(FeasibilityCache, ManyVehiclesOnOneTrajectoryGetTheFreshReportsToTheBit) {
  FigureEightParams brisk;
  brisk.lap_s = 5.0;
  const VehicleParams base = sim::default_hexacopter().controller_view({});
  FeasibilityCache cache;
  int feasible = 0, infeasible = 0;
  for (int i = 0; i < 12; ++i) {
    const double f = 0.6 + 0.07 * i;  // 0.6 .. 1.37
    VehicleParams v = base;
    v.mass_kg *= f;
    v.inertia_b_kgm2.diagonal() *= 2.0 - f;
    v.rotors.kf_N_per_radps2 *= 0.5 + 0.5 * f;
    v.max_thrust_N *= 0.5 + 0.5 * f;
    for (const FigureEightParams& p : {FigureEightParams{}, brisk}) {
      const FigureEight eight(p);
      const FeasibilityReport want = feasibility_report(eight, v, 0.0, 30.0, 0.01);
      const FeasibilityReport& got = cache.report(eight, v, 0.0, 30.0, 0.01);
      ASSERT_EQ(got.peaks.size(), want.peaks.size());
      for (std::size_t q = 0; q < want.peaks.size(); ++q) {
        EXPECT_EQ(got.peaks[q].peak, want.peaks[q].peak) << want.peaks[q].quantity << " " << i;
        EXPECT_EQ(got.peaks[q].t_s, want.peaks[q].t_s) << want.peaks[q].quantity << " " << i;
      }
      EXPECT_EQ(got.time_scale, want.time_scale) << i;
      (want.feasible() ? feasible : infeasible)++;
    }
  }
  EXPECT_GT(feasible, 0);
  EXPECT_GT(infeasible, 0);
  EXPECT_EQ(cache.reused(), 0u);  // two trajectories in turn: every check recomputed
  VehicleParams v = base;
  v.mass_kg *= 1.1;
  cache.report(FigureEight(FigureEightParams{}), v, 0.0, 30.0, 0.01);
  cache.report(FigureEight(FigureEightParams{}), v, 0.0, 30.0, 0.01);
  EXPECT_EQ(cache.reused(), 1u);
  // Another gravity changes the attitude itself: nothing kept applies.
  v.gravity_mps2 = 3.7;
  const FeasibilityReport want =
      feasibility_report(FigureEight(FigureEightParams{}), v, 0, 30, 0.01);
  const FeasibilityReport& got = cache.report(FigureEight(FigureEightParams{}), v, 0, 30, 0.01);
  for (std::size_t q = 0; q < want.peaks.size(); ++q)
    EXPECT_EQ(got.peaks[q].peak, want.peaks[q].peak) << want.peaks[q].quantity;
}

}  // namespace
}  // namespace flatflight
