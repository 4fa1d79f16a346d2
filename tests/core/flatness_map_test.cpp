#include "flatflight/core/flatness_map.h"

#include <random>
#include <vector>

#include "flatflight/core/control_model.h"
#include "flatflight/core/rotation.h"
#include "flatflight/core/trajectories.h"
#include "support/matchers.h"

namespace flatflight {
namespace {
using testing::AllNear;
using testing::kRoundTripTol;

constexpr double kMass = 1.5;
constexpr double kG = 9.80665;

TEST(InverseMap, RoundTripOverHeadingsAndTiltsUpTo80Deg) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> heading(-kPi, kPi), angle(-80 * kDegToRad, 80 * kDegToRad),
      thrust(0.5, 60.0);
  int checked = 0;
  while (checked < 20000) {
    const double psi = heading(rng), phi = angle(rng), theta = angle(rng), T = thrust(rng);
    if (std::acos(std::cos(phi) * std::cos(theta)) > 80 * kDegToRad) continue;
    const Vec3 u_p = thrust_acceleration(T, phi, theta, psi, kMass);
    const ThrustAttitude back = thrust_attitude_from_acceleration(u_p, psi, kMass);
    ASSERT_EQ(back.status, MapStatus::kOk);
    EXPECT_NEAR(back.thrust_N, T, kRoundTripTol * T);
    EXPECT_NEAR(back.roll_rad, phi, kRoundTripTol);
    EXPECT_NEAR(back.pitch_rad, theta, kRoundTripTol);
    // And the other way: f_p(f_p^-1(u_p, psi), psi) = u_p (docs/paper.md, erratum 3).
    EXPECT_TRUE(
        AllNear(thrust_acceleration(back.thrust_N, back.roll_rad, back.pitch_rad, psi, kMass), u_p,
                kRoundTripTol));
    ++checked;
  }
}

TEST(InverseMap, AcceleratingNorthPitchesNoseDown) {
  // The printed eqs. (19)-(22) get this sign wrong (docs/paper.md, erratum 3).
  const ThrustAttitude a = thrust_attitude_from_acceleration(Vec3(1.0, 0.0, -kG), 0.0, kMass);
  EXPECT_LT(a.pitch_rad, 0.0);
  EXPECT_NEAR(a.roll_rad, 0.0, 1e-15);
  const ThrustAttitude b = thrust_attitude_from_acceleration(Vec3(0.0, 1.0, -kG), 0.0, kMass);
  EXPECT_GT(b.roll_rad, 0.0);  // east: right wing down
  // Heading east (psi = 90 deg): accelerating north is now a roll to the left.
  const ThrustAttitude c = thrust_attitude_from_acceleration(Vec3(1.0, 0.0, -kG), kPi / 2, kMass);
  EXPECT_LT(c.roll_rad, 0.0);
  EXPECT_NEAR(c.pitch_rad, 0.0, 1e-12);
}

TEST(InverseMap, SingularCasesAreReportedNotNaN) {
  const ThrustAttitude ff = thrust_attitude_from_acceleration(Vec3::Zero(), 0.3, kMass);
  EXPECT_EQ(ff.status, MapStatus::kFreeFall);
  EXPECT_FALSE(std::isnan(ff.roll_rad) || std::isnan(ff.pitch_rad) || std::isnan(ff.thrust_N));
  // Thrust straight east at psi = 0: roll exactly 90 deg.
  const ThrustAttitude side = thrust_attitude_from_acceleration(Vec3(0.0, 5.0, 0.0), 0.0, kMass);
  EXPECT_EQ(side.status, MapStatus::kRollSingular);
  EXPECT_FALSE(std::isnan(side.pitch_rad));
  const ThrustAttitude nan = thrust_attitude_from_acceleration(Vec3(std::nan(""), 0, 0), 0, kMass);
  EXPECT_EQ(nan.status, MapStatus::kFreeFall);
  EXPECT_NE(std::string(to_string(MapStatus::kFreeFall)).find("free fall"), std::string::npos);
}

TEST(InverseMap, StatusAloneIsTheMapsStatus) {
  // Regular, free fall (by a hair either side of the threshold), roll 90 deg and just off it,
  // NaN: the status-only test agrees with the whole map's, whatever the heading.
  const double e = kMinCosRoll * 5.0;
  const std::vector<Vec3> cases = {Vec3(1.0, -2.0, -kG),
                                   Vec3::Zero(),
                                   Vec3(0.9 * kFreeFallAccel_mps2, 0.0, 0.0),
                                   Vec3(0.0, 0.0, -1.1 * kFreeFallAccel_mps2),
                                   Vec3(0.0, 5.0, 0.0),
                                   Vec3(e, 5.0, 0.0),
                                   Vec3(0.0, 5.0, 0.2 * kMinCosRoll),
                                   Vec3(std::nan(""), 0.0, -kG),
                                   Vec3(3.0, 0.0, 1.0)};
  int singular = 0, regular = 0;
  for (const Vec3& u : cases) {
    for (double psi : {0.0, 0.7, -2.5, kPi / 2}) {
      const MapStatus whole = thrust_attitude_from_acceleration(u, psi, kMass).status;
      EXPECT_EQ(thrust_attitude_status(u, psi), whole) << u.transpose() << " psi " << psi;
      (whole == MapStatus::kOk ? regular : singular)++;
    }
  }
  EXPECT_GT(regular, 0);
  EXPECT_GT(singular, 0);
  EXPECT_EQ(thrust_attitude_status(Vec3(0.0, 5.0, 0.0), 0.0), MapStatus::kRollSingular);
  EXPECT_EQ(thrust_attitude_status(Vec3(5.0, 0.0, 0.0), kPi / 2), MapStatus::kRollSingular);
  EXPECT_EQ(thrust_attitude_status(Vec3(5.0, 0.0, 0.0), 0.0), MapStatus::kOk);  // pitch 90 deg
  EXPECT_EQ(thrust_attitude_status(Vec3::Zero(), 0.0), MapStatus::kFreeFall);
}

FigureEight paper_path(HeadingProfile::Mode mode) {
  FigureEightParams p;
  p.heading.mode = mode;
  return FigureEight(p);
}

TEST(FeedForward, TiltRatesMatchFiniteDifferencesOfTheInverseMap) {
  for (auto mode : {HeadingProfile::Mode::kConstant, HeadingProfile::Mode::kRotating}) {
    FigureEightParams p;
    p.lap_s = 5.0;  // aggressive: tilts of tens of degrees
    p.heading.mode = mode;
    const FigureEight f(p);
    const double h = 1e-5;
    for (double t : {0.1, 1.3, 2.2, 3.9}) {
      auto angles = [&](double tt) {
        const FlatOutput y = f.sample(tt);
        return thrust_attitude_from_acceleration(y.a_ned_mps2 - Vec3(0, 0, kG), y.psi_rad, kMass);
      };
      const FeedForward ff = feed_forward(f.sample(t), kMass, kG);
      ASSERT_EQ(ff.status, MapStatus::kOk);
      EXPECT_NEAR((angles(t + h).roll_rad - angles(t - h).roll_rad) / (2 * h),
                  ff.tilt_rates.roll_rate_radps, 1e-7);
      EXPECT_NEAR((angles(t + h).pitch_rad - angles(t - h).pitch_rad) / (2 * h),
                  ff.tilt_rates.pitch_rate_radps, 1e-7);
      // Eq. (23) is eq. (16) solved for r: psi' = q sin(phi)/cos(theta) + r cos(phi)/cos(theta).
      const double phi = ff.command.roll_rad, theta = ff.command.pitch_rad;
      const double q = ff.omega_b_radps.y(), r = ff.command.yaw_rate_radps;
      EXPECT_NEAR(q * std::sin(phi) / std::cos(theta) + r * std::cos(phi) / std::cos(theta),
                  f.sample(t).psi_rate_radps, 1e-12);
      EXPECT_NEAR(r, ff.omega_b_radps.z(), 1e-12);
    }
  }
}

TEST(FeedForward, PaperFigureEightStaysInsideFig4Range) {
  for (auto mode : {HeadingProfile::Mode::kConstant, HeadingProfile::Mode::kRotating}) {
    const FigureEight f = paper_path(mode);
    double max_roll = 0, max_pitch = 0, max_speed = 0;
    for (int i = 0; i <= 1500; ++i) {
      const FlatOutput y = f.sample(i * 0.01);
      const FeedForward ff = feed_forward(y, kMass, kG);
      ASSERT_EQ(ff.status, MapStatus::kOk);
      max_roll = std::max(max_roll, std::abs(ff.command.roll_rad));
      max_pitch = std::max(max_pitch, std::abs(ff.command.pitch_rad));
      max_speed = std::max(max_speed, y.v_ned_mps.norm());
    }
    EXPECT_LE(max_roll, 5 * kDegToRad);
    EXPECT_LE(max_pitch, 5 * kDegToRad);
    EXPECT_GT(max_roll, 1 * kDegToRad);  // and it is not trivially level
    EXPECT_LE(max_speed, 1.05);
  }
}

// Feeds nu = (T, phi, theta, r) of the flatness map open-loop to the ideal 7-state model of
// eq. (17), with u_p = f_p(x, nu) (eq. 15, using the model's own heading) and
// u_psi = f_psi(nu, q) (eq. 16), and integrates with RK4.
double open_loop_drift(const Trajectory& f, double duration, double dt) {
  const ControlModel m = paper_control_model();
  auto rhs = [&](double t, const ControlState& x) {
    const FeedForward ff = feed_forward(f.sample(t), kMass, kG);
    const double phi = ff.command.roll_rad, theta = ff.command.pitch_rad;
    ControlInput u;
    u.head<3>() = thrust_acceleration(ff.command.thrust_N, phi, theta, x(6), kMass);
    u(3) = ff.omega_b_radps.y() * std::sin(phi) / std::cos(theta) +
           ff.command.yaw_rate_radps * std::cos(phi) / std::cos(theta);
    return ControlState(m.A * x + m.B * u + m.b * kG);
  };
  ControlState x = reference_state(f.sample(0.0));
  double drift = 0.0;
  const int n = static_cast<int>(std::lround(duration / dt));
  for (int i = 0; i < n; ++i) {
    const double t = i * dt;
    const ControlState k1 = rhs(t, x), k2 = rhs(t + dt / 2, x + dt / 2 * k1),
                       k3 = rhs(t + dt / 2, x + dt / 2 * k2), k4 = rhs(t + dt, x + dt * k3);
    x += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    drift = std::max(drift, (x.head<3>() - f.sample(t + dt).p_ned_m).norm());
  }
  return drift;
}

TEST(FeedForward, OpenLoopOnTheIdealModelReproducesTheTrajectory) {
  for (auto mode : {HeadingProfile::Mode::kConstant, HeadingProfile::Mode::kRotating}) {
    const FigureEight f = paper_path(mode);
    EXPECT_LE(open_loop_drift(f, 15.0, 1e-3), 1e-6);
  }
}

TEST(FlatnessMap, ReferenceStateAndInput) {
  const FlatOutput y = paper_path(HeadingProfile::Mode::kRotating).sample(2.0);
  const ControlState x = reference_state(y);
  EXPECT_TRUE(AllNear(x.head<3>(), y.p_ned_m, 0.0));
  EXPECT_TRUE(AllNear(x.segment<3>(3), y.v_ned_mps, 0.0));
  EXPECT_EQ(x(6), y.psi_rad);
  const ControlInput u = reference_input(y, kG);
  EXPECT_TRUE(AllNear(u.head<3>(), y.a_ned_mps2 - Vec3(0, 0, kG), 0.0));
  EXPECT_EQ(u(3), y.psi_rate_radps);
}

}  // namespace
}  // namespace flatflight
