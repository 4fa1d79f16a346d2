// The check between samples: a planned path's peaks bounded over every instant (interval
// arithmetic on its polynomials' Bernstein bounds, feasibility.h), against dense sampling, and
// the segment shorter than any sampling step that a 100 Hz check passed.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "flatflight/core/feasibility.h"
#include "flatflight/core/full_flatness_map.h"
#include "flatflight/io/config.h"
#include "flatflight/planning/min_snap_trajectory.h"
#include "flatflight/sim/simulator.h"

namespace flatflight {
namespace {

// The same trajectory without its bounds: what a sampled check sees.
class SamplesOnly final : public Trajectory {
 public:
  explicit SamplesOnly(const Trajectory& t) : t_(t) {}
  FlatOutput sample(double t) const override { return t_.sample(t); }
  double period_s() const override { return t_.period_s(); }

 private:
  const Trajectory& t_;
};

TEST(Interval, ThePolynomialRangeHoldsEverySampleAndItsEndsExactly) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coeff(-3.0, 3.0), at(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    std::array<double, 8> c{};
    for (double& x : c) x = coeff(rng);
    double u0 = at(rng), u1 = at(rng);
    if (u0 > u1) std::swap(u0, u1);
    const auto p = [&](double u) {
      double v = 0.0;
      for (int i = 7; i >= 0; --i) v = v * u + c[static_cast<std::size_t>(i)];
      return v;
    };
    const Interval r = polynomial_range(c, 8, u0, u1);
    double lo = 1e300, hi = -1e300;
    for (int i = 0; i <= 2000; ++i) {
      const double v = p(u0 + (u1 - u0) * i / 2000.0);
      lo = std::min(lo, v), hi = std::max(hi, v);
    }
    ASSERT_LE(r.lo, lo + 1e-12) << trial;
    ASSERT_GE(r.hi, hi - 1e-12) << trial;
    // The first and last Bernstein coefficients are the values at the ends.
    EXPECT_LE(r.lo, std::min(p(u0), p(u1)) + 1e-12);
    // Quadratic convergence: on a short interval the range is nearly the samples'.
    const Interval narrow = polynomial_range(c, 8, u0, u0 + 1e-3);
    EXPECT_NEAR(narrow.hi - narrow.lo, std::abs(p(u0 + 1e-3) - p(u0)), 1e-5);
  }
  EXPECT_FALSE((Interval(1.0) / Interval(-1.0, 2.0)).bounded());
  const Interval s = sin(Interval(1.0, 2.0));  // the crest pi/2 inside
  EXPECT_DOUBLE_EQ(s.hi, 1.0);
  EXPECT_DOUBLE_EQ(s.lo, std::sin(1.0));
  const Interval c = cos(Interval(3.0, 3.5));  // the trough pi inside
  EXPECT_DOUBLE_EQ(c.lo, -1.0);
}

TEST(Interval, TheDerivativesRangesFromOneConversionAreEachDerivativesOwn) {
  // derivative_ranges takes the derivatives' Bernstein coefficients as differences of the
  // polynomial's: the same bounds as converting each derivative (to 1e-8 of their size: a third
  // difference on 1/64 of the interval loses about 2^20 ulps, measured 6e-12), on wide intervals
  // and on the narrow ones it converts one by one, and each holds the derivative's samples.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> coeff(-3.0, 3.0), at(0.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    std::array<double, 7> c{};
    for (double& x : c) x = coeff(rng);
    double u0 = at(rng), u1 = at(rng);
    if (u0 > u1) std::swap(u0, u1);
    if (trial % 3 == 0) u1 = std::min(1.0, u0 + 1e-3);  // below kMinDifferenceWidth
    Interval r[5];
    derivative_ranges(c, 7, u0, u1, 4, r);
    std::array<double, 7> d = c;  // the k-th derivative's coefficients
    for (std::size_t k = 0; k <= 4; ++k) {
      const Interval own = polynomial_range(d, 7 - k, u0, u1);
      const double scale = 1.0 + std::max(std::abs(own.lo), std::abs(own.hi));
      ASSERT_NEAR(r[k].lo, own.lo, 1e-8 * scale) << trial << " k " << k;
      ASSERT_NEAR(r[k].hi, own.hi, 1e-8 * scale) << trial << " k " << k;
      for (int i = 0; i <= 200; ++i) {
        const double u = u0 + (u1 - u0) * i / 200.0;
        double v = 0.0;
        for (std::size_t m = 7 - k; m-- > 0;) v = v * u + d[m];
        ASSERT_LE(r[k].lo, v + 1e-9 * scale)
            << trial << " k " << k << " u0 " << u0 << " u1 " << u1 << " own " << own.lo << " i "
            << i << " diff " << r[k].lo - v;
        ASSERT_GE(r[k].hi, v - 1e-9 * scale);
      }
      for (std::size_t m = 0; m + 1 < 7; ++m) d[m] = d[m + 1] * static_cast<double>(m + 1);
      d[6 - k] = 0.0;
    }
  }
}

TEST(Interval, TheSumOfSquaresHoldsItsSamplesAndIsTheSpeedNotTheBoxsCorner) {
  // Three random sextics (a septic's velocity): the range of p0^2 + p1^2 + p2^2 from their
  // Bernstein coefficients holds every sample, is no wider than the box's (the squares' hull),
  // and on a narrow interval is the samples' own range.
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> coeff(-3.0, 3.0), at(0.0, 1.0);
  const auto sqd = [](double x) { return x * x; };
  const auto value = [](const std::array<double, 8>& c, double u) {
    double v = 0.0;
    for (std::size_t m = 7; m-- > 0;) v = v * u + c[m];
    return v;
  };
  for (int trial = 0; trial < 200; ++trial) {
    std::array<double, 8> c[3]{}, b[3];
    for (auto& p : c)
      for (std::size_t m = 0; m < 7; ++m) p[m] = coeff(rng);
    double u0 = at(rng), u1 = at(rng);
    if (u0 > u1) std::swap(u0, u1);
    Interval box_sq(0.0);
    for (int a = 0; a < 3; ++a) {
      b[a] = bernstein_coefficients(c[a], 7, u0, u1);
      box_sq = box_sq + sq(polynomial_range(c[a], 7, u0, u1));
    }
    const Interval r = bernstein_sum_of_squares(b, 3, 7);
    EXPECT_LE(r.hi, box_sq.hi * (1.0 + 1e-12)) << trial;
    EXPECT_GE(r.lo, 0.0);
    double lo = 1e300, hi = 0.0;
    for (int i = 0; i <= 2000; ++i) {
      const double u = u0 + (u1 - u0) * i / 2000.0;
      const double v = sqd(value(c[0], u)) + sqd(value(c[1], u)) + sqd(value(c[2], u));
      ASSERT_LE(r.lo, v * (1.0 + 1e-12) + 1e-12) << trial;
      ASSERT_GE(r.hi, v * (1.0 - 1e-12) - 1e-12) << trial;
      lo = std::min(lo, v), hi = std::max(hi, v);
    }
    // The ends are attained exactly (the first and last coefficients are the values there).
    EXPECT_NEAR(std::min(r.lo, lo), r.lo, 1e-12 * (1.0 + hi));
    for (int a = 0; a < 3; ++a) b[a] = bernstein_coefficients(c[a], 7, u0, u0 + 1e-3);
    const Interval narrow = bernstein_sum_of_squares(b, 3, 7);
    const double s0 = sqd(value(c[0], u0)) + sqd(value(c[1], u0)) + sqd(value(c[2], u0));
    const double s1 =
        sqd(value(c[0], u0 + 1e-3)) + sqd(value(c[1], u0 + 1e-3)) + sqd(value(c[2], u0 + 1e-3));
    EXPECT_NEAR(narrow.width(), std::abs(s1 - s0), 1e-4 * (1.0 + s0)) << trial;
  }
  // A turn from north to east, v = (1 - u, u): |v|^2 <= 1, while the box [0, 1]^2 has a corner
  // at |v|^2 = 2 (each axis at its peak at another end).
  std::array<double, 8> turn[2]{};
  turn[0][0] = 1.0, turn[0][1] = -1.0;  // 1 - u
  turn[1][1] = 1.0;                     // u
  std::array<double, 8> bt[2] = {bernstein_coefficients(turn[0], 2, 0.0, 1.0),
                                 bernstein_coefficients(turn[1], 2, 0.0, 1.0)};
  const Interval t = bernstein_sum_of_squares(bt, 2, 2);
  EXPECT_DOUBLE_EQ(t.hi, 1.0);  // the ends: |(1, 0)|^2 = |(0, 1)|^2 = 1, not the corner's 2
  EXPECT_DOUBLE_EQ(t.lo, 0.0);  // the middle coefficient (b0 . b1 = 0): below the least, 1/2
}

TEST(ExactCheck, ThePathsSpeedBoundHoldsItsSamplesAndAnInstantIsItsSample) {
  // A turning path: the speed bound of each box holds every 1 ms sample's speed, lies at or
  // below the norm of the velocity's box, and an instant's box is its sample's values.
  WaypointParams p;
  p.waypoints_ned_m = {Vec3(0, 0, -1), Vec3(3, 0, -1), Vec3(3, 3, -1.5), Vec3(0, 3, -1)};
  p.speed_mps = 3.0;
  const MinSnapTrajectory traj(p);
  int tighter = 0;
  for (double t0 = 0.0; t0 < traj.period_s(); t0 += 0.25) {
    const double t1 = std::min(t0 + 0.25, traj.period_s());
    const FlatOutputBox b = *traj.enclose(t0, t1);
    EXPECT_LE(b.speed_sq_m2ps2.hi, squared_norm(b.v_ned_mps).hi * (1.0 + 1e-12));
    tighter += b.speed_sq_m2ps2.hi < 0.99 * squared_norm(b.v_ned_mps).hi;
    EXPECT_LE(b.horizontal_accel_sq_m2ps4.hi,
              (sq(b.a_ned_mps2[0]) + sq(b.a_ned_mps2[1])).hi * (1.0 + 1e-12));
    double a2_peak = 0.0;
    for (double t = t0; t <= t1; t += 1e-3) {
      const FlatOutput y = traj.sample(t);
      const double v2 = y.v_ned_mps.squaredNorm(), a2 = y.a_ned_mps2.head<2>().squaredNorm();
      ASSERT_LE(v2, b.speed_sq_m2ps2.hi * (1.0 + 1e-12) + 1e-12) << t;
      ASSERT_GE(v2, b.speed_sq_m2ps2.lo * (1.0 - 1e-12) - 1e-12) << t;
      ASSERT_LE(a2, b.horizontal_accel_sq_m2ps4.hi * (1.0 + 1e-12) + 1e-12) << t;
      ASSERT_GE(a2, b.horizontal_accel_sq_m2ps4.lo * (1.0 - 1e-12) - 1e-12) << t;
      a2_peak = std::max(a2_peak, a2);
    }
    // Tight too: on a quarter of a second the bound is near the samples' peak.
    EXPECT_LE(b.horizontal_accel_sq_m2ps4.hi, 1.1 * a2_peak + 1e-3) << t0;
  }
  EXPECT_GE(tighter, 3);  // where the path turns, the axes peak apart
  for (double t : {-1.0, 0.0, 0.7, traj.knot_times_s()[1], 2.3, traj.period_s(), 99.0}) {
    const FlatOutput y = traj.sample(t);
    const FlatOutputBox b = *traj.enclose(t, t);
    for (int i = 0; i < 3; ++i) {
      const auto k = static_cast<std::size_t>(i);
      EXPECT_EQ(b.v_ned_mps[k].lo, y.v_ned_mps(i));
      EXPECT_EQ(b.v_ned_mps[k].hi, y.v_ned_mps(i));
      EXPECT_EQ(b.s_ned_mps4[k].hi, y.s_ned_mps4(i));
    }
    EXPECT_EQ(b.speed_sq_m2ps2.hi, y.v_ned_mps.squaredNorm());
    EXPECT_EQ(b.cos_psi.lo, std::cos(y.psi_rad));
  }
}

// A quarter turn, north then east: the speed's and the horizontal acceleration's axes peak at
// other times, so the box of the velocity (or of the acceleration) has a corner the path never
// reaches. With the limits just above the path's own peaks (3e-4 of them), the bounds of |v|^2
// and a_n^2 + a_e^2 prove both within in a few boxes; the corners alone took many more.
TEST(ExactCheck, ATurnsSpeedAndTiltAreBoundedAsTheVehicleFliesThem) {
  WaypointParams p;
  p.waypoints_ned_m = {Vec3(0, 0, -1), Vec3(4, 0, -1), Vec3(4, 4, -1)};
  p.speed_mps = 1.5;
  const MinSnapTrajectory traj(p);
  const VehicleParams hexa = sim::default_hexacopter().controller_view({});
  const FeasibilityReport free = feasibility_report(traj, hexa, 0.0, traj.period_s(), 0.01);
  double speed = 0.0, tilt = 0.0;
  for (const QuantityPeak& q : free.peaks) {
    if (q.quantity == "speed") speed = q.peak;
    if (q.quantity == "tilt") tilt = q.peak;
  }
  ASSERT_GT(speed, 2.0);
  ASSERT_GT(tilt, 5.0);
  PathLimits limits;
  limits.max_speed_mps = speed * (1.0 + 3e-4);
  VehicleParams v = hexa;
  v.max_tilt_rad = tilt * (1.0 + 3e-4) * std::numbers::pi / 180.0;
  const FeasibilityReport r = feasibility_report(traj, v, 0.0, traj.period_s(), 0.01, limits);
  EXPECT_TRUE(r.feasible()) << r.table();
  long boxes = 0;
  EXPECT_EQ(feasible_time_scale(traj, v, 0.0, traj.period_s(), 0.01, limits, &boxes), 1.0);
  // Twice too fast for a limit of half the speed: the fix is the factor 2 (the slowed path's
  // speed bound a half of the path's), to the fix's resolution.
  PathLimits half;
  half.max_speed_mps = 0.5 * speed;
  long fix_boxes = 0;
  const double k = feasible_time_scale(traj, hexa, 0.0, traj.period_s(), 0.01, half, &fix_boxes);
  EXPECT_GE(k, 2.0);
  EXPECT_LE(k, 2.0 * (1.0 + 1e-3));
  EXPECT_LE(fix_boxes, 30);  // measured 23; 83 when the slowed path kept the path's speed bound
  // Measured: 18 boxes; 62 with the speed from the velocity's box, 122 with the tilt from the
  // acceleration's box (the report, every quantity to 1e-3 of its peak: 468).
  EXPECT_LE(boxes, 24);
  EXPECT_GE(boxes, 3);  // at least one a segment
}

TEST(FullFeedForwardBox, APointBoxIsTheMapAndABoxHoldsTheMapOfItsPoints) {
  const Mat3 J = Vec3(0.03, 0.032, 0.058).asDiagonal();
  FlatOutput y;
  y.a_ned_mps2 = Vec3(3.0, -2.0, -1.0);
  y.j_ned_mps3 = Vec3(5.0, 4.0, -3.0);
  y.s_ned_mps4 = Vec3(-20.0, 10.0, 7.0);
  y.psi_rad = 0.7;
  y.psi_rate_radps = 1.3;
  y.psi_accel_radps2 = -2.0;
  const auto box_of = [](const FlatOutput& at, double r) {
    FlatOutputBox b;
    for (int i = 0; i < 3; ++i) {
      const auto k = static_cast<std::size_t>(i);
      b.a_ned_mps2[k] = Interval(at.a_ned_mps2(i) - r, at.a_ned_mps2(i) + r);
      b.j_ned_mps3[k] = Interval(at.j_ned_mps3(i) - r, at.j_ned_mps3(i) + r);
      b.s_ned_mps4[k] = Interval(at.s_ned_mps4(i) - r, at.s_ned_mps4(i) + r);
    }
    b.cos_psi = cos(Interval(at.psi_rad - r, at.psi_rad + r));
    b.sin_psi = sin(Interval(at.psi_rad - r, at.psi_rad + r));
    b.psi_rate_radps = Interval(at.psi_rate_radps - r, at.psi_rate_radps + r);
    b.psi_accel_radps2 = Interval(at.psi_accel_radps2 - r, at.psi_accel_radps2 + r);
    return b;
  };
  const FullFeedForward exact = full_feed_forward(y, 1.0, 9.81, J);
  const FullFeedForwardBox point = full_feed_forward_box(box_of(y, 0.0), 9.81, J);
  ASSERT_TRUE(point.regular);
  EXPECT_NEAR(point.thrust_accel_mps2.lo, exact.thrust_N, 1e-12);
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    EXPECT_NEAR(point.omega_b_radps[k].lo, exact.omega_b_radps(i), 1e-12);
    EXPECT_NEAR(point.omega_b_radps[k].hi, exact.omega_b_radps(i), 1e-12);
    EXPECT_NEAR(point.omega_dot_b_radps2[k].mid(), exact.omega_dot_b_radps2(i), 1e-11);
    EXPECT_NEAR(point.torque_b_Nm[k].mid(), exact.torque_b_Nm(i), 1e-12);
  }
  // Every point of a box maps inside the box's bounds.
  const FullFeedForwardBox box = full_feed_forward_box(box_of(y, 0.05), 9.81, J);
  ASSERT_TRUE(box.regular);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> d(-0.05, 0.05);
  for (int trial = 0; trial < 2000; ++trial) {
    FlatOutput z = y;
    z.a_ned_mps2 += Vec3(d(rng), d(rng), d(rng));
    z.j_ned_mps3 += Vec3(d(rng), d(rng), d(rng));
    z.s_ned_mps4 += Vec3(d(rng), d(rng), d(rng));
    z.psi_rad += d(rng);
    z.psi_rate_radps += d(rng);
    z.psi_accel_radps2 += d(rng);
    const FullFeedForward f = full_feed_forward(z, 1.0, 9.81, J);
    ASSERT_TRUE(box.thrust_accel_mps2.contains(f.thrust_N));
    for (int i = 0; i < 3; ++i) {
      const auto k = static_cast<std::size_t>(i);
      ASSERT_TRUE(box.omega_b_radps[k].contains(f.omega_b_radps(i))) << trial;
      ASSERT_TRUE(box.omega_dot_b_radps2[k].contains(f.omega_dot_b_radps2(i))) << trial;
      ASSERT_TRUE(box.torque_b_Nm[k].contains(f.torque_b_Nm(i))) << trial;
    }
  }
}

// The tilt's bound over a box of accelerations is its steepest corner: the largest horizontal
// and the least upward thrust acceleration, not the quotient of two intervals (which gave a
// vertical path up to 58 deg of tilt in a box of +-3 m/s^2).
TEST(ExactCheck, TheTiltBoundIsTheBoxsSteepestCorner) {
  const double g = 9.81;
  FlatOutputBox vertical;
  vertical.a_ned_mps2 = {Interval(0.0), Interval(0.0), Interval(-3.0, 3.0)};
  EXPECT_EQ(full_feed_forward_box(vertical, g, Mat3::Identity()).cos_tilt.lo, 1.0);
  FlatOutputBox b;
  b.a_ned_mps2 = {Interval(0.5, 1.0), Interval(-1.0, -0.5), Interval(-2.0, 1.0)};
  const double lo = full_feed_forward_box(b, g, Mat3::Identity()).cos_tilt.lo;
  EXPECT_NEAR(lo, (g - 1.0) / std::sqrt(2.0 + (g - 1.0) * (g - 1.0)), 1e-12);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 a(0.5 + 0.5 * u(rng), -1.0 + 0.5 * u(rng), -2.0 + 3.0 * u(rng));
    const double cos_tilt = (g - a.z()) / (a - Vec3(0, 0, g)).norm();
    ASSERT_LE(lo, cos_tilt + 1e-15) << i;
  }
}

// The tilt's horizontal part from the trajectory's own a_n^2 + a_e^2 where it has one: a box
// of a_n and a_e in [0, 3] each has a corner at 3 sqrt(2) m/s^2 that a turn with |a_h| <= 3
// never reaches.
TEST(ExactCheck, TheTiltBoundTakesTheTrajectorysHorizontalAcceleration) {
  const double g = 9.81;
  FlatOutputBox b;
  b.a_ned_mps2 = {Interval(0.0, 3.0), Interval(0.0, 3.0), Interval(0.0)};
  const double corner = full_feed_forward_box(b, g, Mat3::Identity()).cos_tilt.lo;
  EXPECT_NEAR(corner, g / std::hypot(g, 3.0 * std::sqrt(2.0)), 1e-12);
  b.horizontal_accel_sq_m2ps4 = Interval(0.0, 9.0);
  EXPECT_NEAR(full_feed_forward_box(b, g, Mat3::Identity()).cos_tilt.lo, g / std::hypot(g, 3.0),
              1e-12);
  b.horizontal_accel_sq_m2ps4 = Interval(0.0, 100.0);  // looser than the box: the box's
  EXPECT_NEAR(full_feed_forward_box(b, g, Mat3::Identity()).cos_tilt.lo, corner, 1e-12);
}

// A random course: 3 to 5 waypoints in a 12 m x 12 m x 3 m hall, flown at 0.5 to 4 m/s, some
// stops, every heading mode a path can have.
WaypointParams random_course(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> xy(0.0, 12.0), z(-3.0, -0.5), speed(0.5, 4.0), u(0.0, 1.0),
      psi(-3.0, 3.0);
  WaypointParams p;
  const int n = 3 + static_cast<int>(u(rng) * 3.0);
  p.waypoints_ned_m.clear();
  for (int i = 0; i < n; ++i) p.waypoints_ned_m.emplace_back(xy(rng), xy(rng), z(rng));
  p.speed_mps = speed(rng);
  const double mode = u(rng);
  using M = HeadingProfile::Mode;
  p.heading.mode = mode < 0.25   ? M::kConstant
                   : mode < 0.5  ? M::kRate
                   : mode < 0.75 ? M::kWaypoints
                                 : M::kAlongPath;
  p.heading.psi0_rad = psi(rng);
  p.heading.rate_radps = 0.5 * psi(rng);
  p.constraints.assign(static_cast<std::size_t>(n), WaypointConstraint{});
  for (auto& c : p.constraints) {
    c.stop = u(rng) < 0.3;
    if (p.heading.mode == M::kWaypoints) c.psi_rad = psi(rng);
  }
  return p;
}

// 100 random courses, for the hexacopter and the racer in turn: every peak of the bounded check
// is attained (at least what a 1 kHz sampling finds, to its resolution), no 1 kHz sample
// exceeds its bound, and the two agree on every verdict but where a peak sits within 3e-4 of a
// limit.
TEST(ExactCheck, OnAHundredRandomCoursesItAgreesWithA1kHzSampling) {
  std::mt19937_64 rng(2026);
  const VehicleParams hexa = sim::default_hexacopter().controller_view({});
  const VehicleParams racer =
      io::parse_config("", {"vehicle.preset=racer_5in"}).vehicle.controller_view({});
  int infeasible = 0, checked = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const WaypointParams p = random_course(rng);
    const MinSnapTrajectory traj(p);
    for (const VehicleParams* v : {trial % 2 ? &hexa : &racer}) {
      const double end = traj.period_s();
      const FeasibilityReport exact = feasibility_report(traj, *v, 0.0, end, 0.01);
      const FeasibilityReport dense = feasibility_report(SamplesOnly(traj), *v, 0.0, end, 0.001);
      ASSERT_EQ(exact.peaks.size(), dense.peaks.size());
      bool near_a_limit = false;
      for (std::size_t q = 0; q < exact.peaks.size(); ++q) {
        const QuantityPeak &e = exact.peaks[q], &d = dense.peaks[q];
        const double sign = e.floor ? -1.0 : 1.0;
        const double res = 2e-3 * std::max(std::abs(e.peak), std::abs(d.peak)) + 1e-9;
        ASSERT_GE(sign * (e.bound - d.peak), -1e-9) << trial << " " << e.quantity;
        // Beyond its limit a peak is not refined (at least the one reported): both say so.
        if (!e.within() && !(e.floor ? e.peak >= e.limit : e.peak <= e.limit)) {
          EXPECT_FALSE(d.within()) << trial << " " << e.quantity;
          continue;
        }
        // Unbounded (a quantity without a limit next to a roll of 90 deg): at least the peak.
        if (std::isinf(e.bound)) continue;
        ASSERT_GE(sign * (e.peak - d.peak), -res) << trial << " " << e.quantity;
        if (!std::isnan(e.limit) && std::abs(d.peak - e.limit) < 3e-4 * std::abs(e.limit))
          near_a_limit = true;
      }
      if (!near_a_limit) {
        EXPECT_EQ(exact.feasible(), dense.feasible()) << trial << "\n" << exact.table();
        ++checked;
      }
      infeasible += exact.feasible() ? 0 : 1;
    }
  }
  // Both verdicts occur (the courses are not all easy), nearly every case is compared.
  EXPECT_GT(infeasible, 10);
  EXPECT_LT(infeasible, 90);
  EXPECT_GT(checked, 95);
}

// A 1 m jump in 1e-9 s: a 100 Hz sampling sees only the rest at t = 0 and passed it (peak
// acceleration 0); the bounds start from one box per segment, however short.
TEST(ExactCheck, ASegmentShorterThanTheSamplingIsCaughtAndItsFixFits) {
  WaypointParams p;
  p.waypoints_ned_m = {Vec3(0, 0, -1), Vec3(1, 0, -1)};
  p.segment_s = {1e-9};
  const MinSnapTrajectory jump(p);
  const VehicleParams v = sim::default_hexacopter().controller_view({});
  const FeasibilityReport sampled = feasibility_report(SamplesOnly(jump), v, 0.0, 5.0, 0.01);
  EXPECT_TRUE(sampled.feasible());
  const FeasibilityReport r = feasibility_report(jump, v, 0.0, 5.0, 0.01);
  ASSERT_FALSE(r.feasible());
  // The peak acceleration of a rest-to-rest septic over d in T: 7.51 d / T^2 (time_allocation.h).
  const QuantityPeak& accel = r.peaks[7];
  ASSERT_EQ(accel.quantity, "acceleration");
  EXPECT_NEAR(accel.peak, 7.51 / 1e-18, 0.01 * 7.51 / 1e-18);
  EXPECT_GE(accel.bound, accel.peak);
  ASSERT_TRUE(std::isfinite(r.time_scale));
  p.segment_s = {1e-9 * r.time_scale};
  const MinSnapTrajectory fixed(p);
  EXPECT_TRUE(feasibility_report(fixed, v, 0.0, 5.0, 0.01).feasible());
  // Within twice the fix's last step of the least factor: a little faster does not fit.
  p.segment_s = {1e-9 * r.time_scale * 0.5};
  EXPECT_FALSE(feasibility_report(MinSnapTrajectory(p), v, 0.0, 5.0, 0.01).feasible());
}

// The verdict and fix alone (feasible_time_scale, what the time allocation asks) are the full
// report's to the bit: 1 where it is feasible, its time_scale where not, on 30 random courses
// (both verdicts) and the 1e-9 s jump, which only the bounds find infeasible.
TEST(ExactCheck, TheVerdictAndFixAloneAreTheReportsToTheBit) {
  std::mt19937_64 rng(99);
  const VehicleParams racer =
      io::parse_config("", {"vehicle.preset=racer_5in"}).vehicle.controller_view({});
  int infeasible = 0;
  const auto same = [&](const Trajectory& t, double end) {
    const FeasibilityReport r = feasibility_report(t, racer, 0.0, end, 0.01);
    const double k = feasible_time_scale(t, racer, 0.0, end, 0.01);
    EXPECT_EQ(k, r.feasible() ? 1.0 : r.time_scale) << r.table();
    infeasible += r.feasible() ? 0 : 1;
  };
  for (int trial = 0; trial < 30; ++trial) {
    const MinSnapTrajectory traj(random_course(rng));
    same(traj, traj.period_s());
  }
  EXPECT_GT(infeasible, 3);
  EXPECT_LT(infeasible, 27);
  WaypointParams p;
  p.waypoints_ned_m = {Vec3(0, 0, -1), Vec3(1, 0, -1)};
  p.segment_s = {1e-9};
  const MinSnapTrajectory jump(p);
  same(jump, 5.0);
  EXPECT_GT(feasible_time_scale(jump, racer, 0.0, 5.0, 0.01), 1e8);
}

// A vertical step of 1 mm in 0.0537 s (no tilt, no rates: only the acceleration changes): a
// 100 Hz sampling sees 6 instants of it and misses its acceleration peak. With the limit just
// below the peak (0.2%), the samples pass and the verdict alone must find the peak between them
// and fix it as the report does; just above it (0.2%), both verdicts are feasible.
TEST(ExactCheck, TheVerdictAloneFindsAPeakBetweenTheSamplesAndItsFix) {
  WaypointParams p;
  p.waypoints_ned_m = {Vec3(0, 0, -1), Vec3(0, 0, -1.001)};
  p.segment_s = {0.0537};
  const MinSnapTrajectory step(p);
  const VehicleParams v;
  const auto accel = [](const FeasibilityReport& r) { return r.peaks[7].peak; };
  const double dense = accel(feasibility_report(SamplesOnly(step), v, 0.0, 1.0, 1e-5));
  const double sparse = accel(feasibility_report(SamplesOnly(step), v, 0.0, 1.0, 0.01));
  ASSERT_LT(sparse, 0.99 * dense);  // the samples miss the peak by more than 1%
  PathLimits limits;
  limits.max_accel_mps2 = 0.998 * dense;
  ASSERT_TRUE(feasibility_report(SamplesOnly(step), v, 0.0, 1.0, 0.01, limits).feasible());
  const FeasibilityReport r = feasibility_report(step, v, 0.0, 1.0, 0.01, limits);
  ASSERT_FALSE(r.feasible());
  const double k = feasible_time_scale(step, v, 0.0, 1.0, 0.01, limits);
  EXPECT_EQ(k, r.time_scale);
  // The least factor for the acceleration is sqrt(1 / 0.998): the fix is at most twice as far
  // beyond 1 (its steps double).
  const double least = std::sqrt(1.0 / 0.998);
  EXPECT_GT(k, least);
  EXPECT_LE(k, 1.0 + 2.0 * (least - 1.0));
  limits.max_accel_mps2 = 1.002 * dense;
  EXPECT_EQ(feasible_time_scale(step, v, 0.0, 1.0, 0.01, limits), 1.0);
  EXPECT_TRUE(feasibility_report(step, v, 0.0, 1.0, 0.01, limits).feasible())
      << feasibility_report(step, v, 0.0, 1.0, 0.01, limits).table();
}

}  // namespace
}  // namespace flatflight
