#include "flatflight/planning/min_snap_trajectory.h"

#include <Eigen/LU>
#include <bit>
#include <limits>
#include <numbers>
#include <optional>
#include <random>

#include "flatflight/core/errors.h"
#include "flatflight/core/feasibility.h"
#include "support/matchers.h"

namespace flatflight {
namespace {
using testing::AllNear;

constexpr double kKnotTol = 1e-9;  // waypoint interpolation and continuity at the knots

WaypointParams random_path(std::uint64_t seed, int points) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-2.0, 2.0), dur(0.8, 3.0);
  WaypointParams p;
  p.waypoints_ned_m.clear();
  for (int i = 0; i < points; ++i)
    p.waypoints_ned_m.emplace_back(u(rng), u(rng), -1.0 + 0.3 * u(rng));
  for (int i = 0; i + 1 < points; ++i) p.segment_s.push_back(dur(rng));
  return p;
}

TEST(MinSnap, TwoPointsGiveTheRestToRestSeptic) {
  // With one segment the optimum is p0 + (p1 - p0)(35 s^4 - 84 s^5 + 70 s^6 - 20 s^7).
  WaypointParams p;
  p.waypoints_ned_m = {Vec3(0, 0, -1), Vec3(2, -1, -2)};
  p.segment_s = {4.0};
  const MinSnapTrajectory traj(p);
  for (double t : {0.3, 1.0, 2.0, 3.7}) {
    const double s = t / 4.0;
    const double shape =
        35 * std::pow(s, 4) - 84 * std::pow(s, 5) + 70 * std::pow(s, 6) - 20 * std::pow(s, 7);
    EXPECT_TRUE(AllNear(
        traj.sample(t).p_ned_m,
        p.waypoints_ned_m[0] + shape * (p.waypoints_ned_m[1] - p.waypoints_ned_m[0]), 1e-12));
  }
}

TEST(MinSnap, PassesThroughWaypointsAtRestAtBothEndsAndSmoothAtKnots) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const WaypointParams p = random_path(seed, 2 + static_cast<int>(seed % 6));
    const MinSnapTrajectory traj(p);
    const auto& knots = traj.knot_times_s();
    for (size_t i = 0; i < knots.size(); ++i)
      EXPECT_TRUE(AllNear(traj.sample(knots[i]).p_ned_m, p.waypoints_ned_m[i], kKnotTol));
    for (double t : {0.0, traj.period_s()}) {
      const FlatOutput y = traj.sample(t);
      EXPECT_TRUE(AllNear(y.v_ned_mps, Vec3::Zero(), kKnotTol));
      EXPECT_TRUE(AllNear(y.a_ned_mps2, Vec3::Zero(), kKnotTol));
      EXPECT_TRUE(AllNear(y.j_ned_mps3, Vec3::Zero(), kKnotTol));
    }
    for (size_t i = 1; i + 1 < knots.size(); ++i) {
      const FlatOutput a = traj.sample(knots[i] - 1e-10), b = traj.sample(knots[i] + 1e-10);
      EXPECT_TRUE(AllNear(a.v_ned_mps, b.v_ned_mps, 1e-7));
      EXPECT_TRUE(AllNear(a.a_ned_mps2, b.a_ned_mps2, 1e-7));
      EXPECT_TRUE(AllNear(a.j_ned_mps3, b.j_ned_mps3, 1e-6));
      EXPECT_TRUE(AllNear(a.s_ned_mps4, b.s_ned_mps4, 1e-5));
    }
  }
}

TEST(MinSnap, ThePositionAloneIsTheSamplesPosition) {
  // The corridor check reads position_ned_m: bit for bit sample's, at the knots, inside every
  // segment, before the start and after the end (at rest there), and for a NaN time.
  const WaypointParams p = random_path(7, 6);
  const MinSnapTrajectory traj(p);
  std::vector<double> times = traj.knot_times_s();
  for (int i = -20; i <= 520; ++i) times.push_back(traj.period_s() * i / 500.0);
  times.push_back(std::numeric_limits<double>::quiet_NaN());
  for (double t : times) {
    const Vec3 a = traj.position_ned_m(t), b = traj.sample(t).p_ned_m;
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(std::bit_cast<std::uint64_t>(a(k)), std::bit_cast<std::uint64_t>(b(k))) << t;
  }
  EXPECT_TRUE(AllNear(traj.position_ned_m(-1.0), p.waypoints_ned_m.front(), kKnotTol));
  EXPECT_TRUE(AllNear(traj.position_ned_m(1e9), p.waypoints_ned_m.back(), kKnotTol));
}

TEST(MinSnap, DerivativesMatchFiniteDifferences) {
  const MinSnapTrajectory traj(random_path(7, 5));
  const double h = 1e-5;
  for (double t = 0.05; t < traj.period_s(); t += 0.37) {
    const FlatOutput m = traj.sample(t - h), p = traj.sample(t + h), y = traj.sample(t);
    EXPECT_TRUE(AllNear((p.p_ned_m - m.p_ned_m) / (2 * h), y.v_ned_mps, 1e-6));
    EXPECT_TRUE(AllNear((p.v_ned_mps - m.v_ned_mps) / (2 * h), y.a_ned_mps2, 1e-6));
    EXPECT_TRUE(AllNear((p.a_ned_mps2 - m.a_ned_mps2) / (2 * h), y.j_ned_mps3, 1e-5));
    EXPECT_TRUE(AllNear((p.j_ned_mps3 - m.j_ned_mps3) / (2 * h), y.s_ned_mps4, 1e-4));
  }
}

// Polynomial helpers in s = t / t_end (coefficients lowest first) for the variation test.
using Poly = std::vector<double>;
Poly multiply(const Poly& a, const Poly& b) {
  Poly c(a.size() + b.size() - 1, 0.0);
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; j < b.size(); ++j) c[i + j] += a[i] * b[j];
  return c;
}
double fourth_derivative(const Poly& a, double s) {
  double v = 0.0, p = 1.0;
  for (size_t j = 4; j < a.size(); ++j, p *= s)
    v += static_cast<double>(j * (j - 1) * (j - 2) * (j - 3)) * a[j] * p;
  return v;
}

// <snap p, snap d> / sqrt(J(p) J(d)) on one axis for the variation
//   d(s) = s^4 (1 - s)^4 prod_interior (s - s_i) g(s),   s = t / t_end,
// g a random cubic: d vanishes at every knot, its first three derivatives vanish at both ends,
// and they are non-zero at the interior knots. Such a d keeps the waypoints, the rest at both
// ends and C3 continuity (what the snap integral needs) and is otherwise free, also at the
// interior waypoints, where the optimum's C4-C6 continuity comes from. Gauss-Legendre with 8
// points per segment integrates the products exactly.
double normalised_cross_term(const Trajectory& traj, const std::vector<double>& knots, int axis,
                             std::mt19937_64& rng) {
  const double gx[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                        -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                        0.7966664774136267,  0.9602898564975363};
  const double gw[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                        0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                        0.2223810344533745, 0.1012285362903763};
  std::normal_distribution<double> nd(0.0, 1.0);
  const double t_end = knots.back();
  Poly d = {0, 0, 0, 0, 1};
  for (int i = 0; i < 4; ++i) d = multiply(d, {1, -1});
  for (size_t i = 1; i + 1 < knots.size(); ++i) d = multiply(d, {-knots[i] / t_end, 1});
  d = multiply(d, {nd(rng), nd(rng), nd(rng), nd(rng)});
  double cross = 0.0, jd = 0.0, jp = 0.0;
  for (size_t i = 0; i + 1 < knots.size(); ++i) {
    const double T = knots[i + 1] - knots[i];
    for (int q = 0; q < 8; ++q) {
      const double t = knots[i] + 0.5 * (gx[q] + 1.0) * T;
      const double snap_d = fourth_derivative(d, t / t_end) / std::pow(t_end, 4);
      const double snap_p = traj.sample(t).s_ned_mps4(axis);
      cross += 0.5 * T * gw[q] * snap_p * snap_d;
      jd += 0.5 * T * gw[q] * snap_d * snap_d;
      jp += 0.5 * T * gw[q] * snap_p * snap_p;
    }
  }
  return cross / std::sqrt(jp * jd);
}

TEST(MinSnap, SnapIsStationaryAgainstEveryAdmissibleVariation) {
  // The snap cost is quadratic, J(p + e d) = J(p) + 2 e <snap p, snap d> + e^2 J(d): p is the
  // optimum only if the cross term vanishes for every admissible d.
  std::mt19937_64 rng(17);
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const MinSnapTrajectory traj(random_path(seed, 4));
    for (int axis = 0; axis < 3; ++axis)
      EXPECT_LE(std::abs(normalised_cross_term(traj, traj.knot_times_s(), axis, rng)), 1e-8)
          << "seed " << seed << " axis " << axis;
  }
}

// A C3 piecewise septic through the same waypoints that is not the optimum: the optimum plus
// a bump on the middle of each segment (zero with its first three derivatives at the knots).
class PerturbedTrajectory final : public Trajectory {
 public:
  explicit PerturbedTrajectory(const MinSnapTrajectory& base) : base_(base) {}
  FlatOutput sample(double t) const override {
    FlatOutput y = base_.sample(t);
    const auto& k = base_.knot_times_s();
    for (size_t i = 0; i + 1 < k.size(); ++i)
      if (t >= k[i] && t < k[i + 1]) {
        const double T = k[i + 1] - k[i], s = (t - k[i]) / T;
        // 0.01 s^4 (1 - s)^4: its fourth derivative in s, then to time.
        const double d4 = 24 - 480 * s + 2160 * s * s - 3360 * s * s * s + 1680 * s * s * s * s;
        y.s_ned_mps4.x() += 0.01 * d4 / std::pow(T, 4);
      }
    return y;
  }
  double period_s() const override { return 0.0; }

 private:
  const MinSnapTrajectory& base_;
};

TEST(MinSnap, TheStationarityTestFailsForAWrongTrajectory) {
  // The check above must reject a trajectory that is not the optimum.
  std::mt19937_64 rng(17);
  const MinSnapTrajectory traj(random_path(1, 4));
  const PerturbedTrajectory wrong(traj);
  EXPECT_GT(std::abs(normalised_cross_term(wrong, traj.knot_times_s(), 0, rng)), 1e-4);
}

TEST(MinSnap, StretchingTimeByKCutsTheSnapCostByKToTheSeventh) {
  const WaypointParams p = random_path(3, 4);
  const double c1 = MinSnapTrajectory(p).snap_cost();
  WaypointParams slow = p;
  for (double& s : slow.segment_s) s *= 2.0;
  EXPECT_GT(c1, 0.0);
  EXPECT_NEAR(MinSnapTrajectory(slow).snap_cost() / c1, std::pow(2.0, -7), 1e-9);
}

TEST(MinSnap, SpeedSetsTheSegmentTimesAndFeasibilityIsChecked) {
  WaypointParams p;  // the default box
  p.speed_mps = 0.5;
  const MinSnapTrajectory traj(p);
  const double length = 4 * std::sqrt(1.0 + 0.25);
  EXPECT_NEAR(traj.period_s(), length / 0.5, 1e-12);
  EXPECT_FALSE(find_infeasibility(traj, VehicleParams{}, 0.0, traj.period_s(), 0.01).has_value());
  p.speed_mps = 3.0;
  const auto bad = find_infeasibility(MinSnapTrajectory(p), VehicleParams{}, 0.0, 10.0, 0.01);
  ASSERT_TRUE(bad.has_value());
  // The first limit broken: the roll rate into the first corner (6 rad/s allowed).
  EXPECT_EQ(bad->limit, "max_roll_pitch_rate_radps");
  EXPECT_GT(bad->value, VehicleParams{}.max_body_rate_radps);
}

// The optimum by a different route: minimise the snap cost directly over every C3 piecewise
// septic through the waypoints, at rest at both ends (the admissible class), by one dense KKT
// solve with the snap Hessian Q of each segment,
//   Q_jl = j!/(j-4)! l!/(l-4)! / (j + l - 7) / T^7   (j, l >= 4, coefficients in tau).
// It never uses the C4-C6 conditions that the planner imposes; equal costs mean the planner's
// conditions are the optimality conditions. Returns the cost summed over the axes.
double kkt_min_snap_cost(const WaypointParams& p, std::optional<Vec3> v_knot1 = std::nullopt) {
  const auto& w = p.waypoints_ned_m;
  const int m = static_cast<int>(p.segment_s.size()), n = 8 * m;
  auto ff = [](int j, int k) {
    double f = 1.0;
    for (int i = 0; i < k; ++i) f *= j - i;
    return f;
  };
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(n, n);
  for (int s = 0; s < m; ++s)
    for (int j = 4; j < 8; ++j)
      for (int l = 4; l < 8; ++l)
        Q(8 * s + j, 8 * s + l) = ff(j, 4) * ff(l, 4) / (j + l - 7) / std::pow(p.segment_s[s], 7);
  std::vector<Eigen::VectorXd> rows;
  std::vector<Vec3> rhs;
  auto row = [&](int s, int k, double tau) {
    Eigen::VectorXd r = Eigen::VectorXd::Zero(n);
    for (int j = k; j < 8; ++j)
      r(8 * s + j) = ff(j, k) * std::pow(tau, j - k) / std::pow(p.segment_s[s], k);
    return r;
  };
  for (int s = 0; s < m; ++s) {
    rows.push_back(row(s, 0, 0.0));
    rhs.push_back(w[s]);
    rows.push_back(row(s, 0, 1.0));
    rhs.push_back(w[s + 1]);
  }
  for (int k = 1; k <= 3; ++k) {
    rows.push_back(row(0, k, 0.0));
    rhs.push_back(Vec3::Zero());
    rows.push_back(row(m - 1, k, 1.0));
    rhs.push_back(Vec3::Zero());
    for (int s = 0; s + 1 < m; ++s) {
      if (k == 1 && s == 0 && v_knot1) {  // the velocity fixed on both sides of knot 1
        rows.push_back(row(0, 1, 1.0));
        rhs.push_back(*v_knot1);
        rows.push_back(row(1, 1, 0.0));
        rhs.push_back(*v_knot1);
        continue;
      }
      rows.push_back(row(s, k, 1.0) - row(s + 1, k, 0.0));
      rhs.push_back(Vec3::Zero());
    }
  }
  const int c = static_cast<int>(rows.size());
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + c, n + c);
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(n + c, 3);
  K.topLeftCorner(n, n) = 2.0 * Q;
  for (int i = 0; i < c; ++i) {
    K.block(n + i, 0, 1, n) = rows[i].transpose();
    K.block(0, n + i, n, 1) = rows[i];
    b.row(n + i) = rhs[i].transpose();
  }
  const Eigen::MatrixXd x = K.fullPivLu().solve(b).topRows(n);
  return (x.transpose() * Q * x).trace();
}

TEST(MinSnap, TheLinearTimeSolveIsTheOptimumOfAnIndependentConstrainedSolve) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const WaypointParams p = random_path(seed, 2 + static_cast<int>(seed % 7));
    const double planned = MinSnapTrajectory(p).snap_cost();
    const double optimum = kkt_min_snap_cost(p);
    EXPECT_LE(std::abs(planned - optimum), 1e-9 * optimum) << "seed " << seed;
  }
}

TEST(MinSnap, VeryDifferentSegmentTimesStillPassThroughEveryWaypoint) {
  // Reported: a 5 mm segment among 1 m ones, and a 0.01 s segment beside 1 s ones, made the
  // dense solve drop segments (the reference sat at the origin, or missed a waypoint by 1.8 m).
  WaypointParams close;
  close.waypoints_ned_m = {Vec3(0, 0, -1), Vec3(0.005, 0, -1), Vec3(1, 0, -1), Vec3(1, 1, -1)};
  WaypointParams quick;
  quick.waypoints_ned_m = {Vec3(0, 0, -1), Vec3(1, 0, -1), Vec3(1, 1, -1), Vec3(0, 1, -1),
                           Vec3(0, 0, -1)};
  quick.segment_s = {0.01, 1, 1, 1};
  for (const WaypointParams& p : {close, quick}) {
    const MinSnapTrajectory traj(p);
    const auto& k = traj.knot_times_s();
    for (std::size_t i = 0; i < k.size(); ++i)
      EXPECT_LE((traj.sample(k[i]).p_ned_m - p.waypoints_ned_m[i]).norm(), 1e-9) << i;
  }
}

TEST(MinSnap, ThousandsOfSegmentsAreSolvedAndChecked) {
  // Linear time and memory: 20,000 segments (the dense solve needed 10 GB for 2,000).
  const WaypointParams p = random_path(5, 20001);
  const MinSnapTrajectory traj(p);
  const auto& k = traj.knot_times_s();
  for (std::size_t i = 0; i < k.size(); i += 997)
    EXPECT_LE((traj.sample(k[i]).p_ned_m - p.waypoints_ned_m[i]).norm(), 1e-9) << i;
  WaypointParams too_many = p;
  too_many.waypoints_ned_m.resize(WaypointParams::kMaxWaypoints + 1, Vec3(0, 0, -1));
  too_many.segment_s.assign(too_many.waypoints_ned_m.size() - 1, 1.0);
  EXPECT_TRUE(testing::ThrowsWithMessage<ConfigError>([&] { MinSnapTrajectory{too_many}; },
                                                      "at most 100001"));
}

TEST(MinSnap, AStopSplitsThePathIntoTwoRestToRestSeptics) {
  // v = a = j = 0 at the middle waypoint: each segment is the one-segment optimum,
  // p0 + (p1 - p0)(35 s^4 - 84 s^5 + 70 s^6 - 20 s^7), and it stays on the straight line.
  WaypointParams p;
  p.waypoints_ned_m = {Vec3(0, 0, -1), Vec3(2, -1, -2), Vec3(2, 1, -1)};
  p.segment_s = {3.0, 2.0};
  p.constraints.resize(3);
  p.constraints[1].stop = true;
  const MinSnapTrajectory traj(p);
  for (double t : {0.4, 1.9, 2.9, 3.3, 4.5}) {
    const int seg = t < 3.0 ? 0 : 1;
    const double T = p.segment_s[static_cast<size_t>(seg)], s = (t - (seg ? 3.0 : 0.0)) / T;
    const double blend =
        35 * std::pow(s, 4) - 84 * std::pow(s, 5) + 70 * std::pow(s, 6) - 20 * std::pow(s, 7);
    const Vec3 a = p.waypoints_ned_m[static_cast<size_t>(seg)];
    const Vec3 b = p.waypoints_ned_m[static_cast<size_t>(seg) + 1];
    EXPECT_TRUE(AllNear(traj.sample(t).p_ned_m, a + (b - a) * blend, 1e-12)) << t;
  }
  const FlatOutput at = traj.sample(3.0);
  EXPECT_LE(at.v_ned_mps.norm(), 1e-9);
  EXPECT_LE(at.a_ned_mps2.norm(), 1e-9);
  EXPECT_LE(at.j_ned_mps3.norm(), 1e-9);
}

TEST(MinSnap, AHoldWaitsAtTheWaypointForItsTime) {
  WaypointParams p;
  p.waypoints_ned_m = {Vec3(0, 0, -1), Vec3(1, 0, -1), Vec3(1, 1, -1)};
  p.segment_s = {2.0, 2.0};
  p.constraints.resize(3);
  p.constraints[1].hold_s = 1.5;
  const MinSnapTrajectory traj(p);
  EXPECT_DOUBLE_EQ(traj.period_s(), 5.5);
  for (double t : {2.0, 2.7, 3.5}) {
    const FlatOutput y = traj.sample(t);
    EXPECT_TRUE(AllNear(y.p_ned_m, Vec3(1, 0, -1), 1e-9)) << t;
    EXPECT_LE(y.v_ned_mps.norm(), 1e-9) << t;
    EXPECT_LE(y.a_ned_mps2.norm(), 1e-9) << t;
  }
  EXPECT_TRUE(AllNear(traj.sample(5.5).p_ned_m, Vec3(1, 1, -1), 1e-9));
}

TEST(MinSnap, AGivenVelocityIsMetAndTheRestIsOptimal) {
  // Pass through the middle waypoint at a given velocity. The optimum of the constrained
  // problem by the independent KKT route (the velocity fixed on both sides) has the same cost.
  WaypointParams p = random_path(9, 3);
  p.constraints.resize(3);
  p.constraints[1].velocity_ned_mps = Vec3(0.4, -0.3, 0.1);
  const MinSnapTrajectory traj(p);
  const double t1 = p.segment_s[0];
  EXPECT_TRUE(AllNear(traj.sample(t1 - 1e-12).v_ned_mps, Vec3(0.4, -0.3, 0.1), 1e-9));
  EXPECT_TRUE(AllNear(traj.sample(t1 + 1e-12).v_ned_mps, Vec3(0.4, -0.3, 0.1), 1e-9));
  const double optimum = kkt_min_snap_cost(p, Vec3(0.4, -0.3, 0.1));
  EXPECT_LE(std::abs(traj.snap_cost() - optimum), 1e-9 * optimum);
  // And it is not the free optimum.
  WaypointParams free_p = p;
  free_p.constraints.clear();
  EXPECT_LT(MinSnapTrajectory(free_p).snap_cost(), traj.snap_cost() * (1 - 1e-6));
}

TEST(MinSnap, TheRectangleWithStopsStaysOnItsEdges) {
  // The 2 m x 1 m rectangle at 1.5 m that used to swing 0.56 m outside its 1 m width.
  WaypointParams p;
  p.waypoints_ned_m = {Vec3(0, 0, -1.5), Vec3(2, 0, -1.5), Vec3(2, 1, -1.5), Vec3(0, 1, -1.5),
                       Vec3(0, 0, -1.5)};
  p.constraints.resize(5);
  for (auto& c : p.constraints) c.stop = true;
  const MinSnapTrajectory traj(p);
  double worst = 0.0;
  for (double t = 0.0; t <= traj.period_s(); t += 0.01) {
    const Vec3 q = traj.sample(t).p_ned_m;
    // Distance to the nearest edge of the rectangle's outline.
    const double dn = std::min(std::abs(q.x()), std::abs(q.x() - 2.0));
    const double de = std::min(std::abs(q.y()), std::abs(q.y() - 1.0));
    const bool inside =
        q.x() >= -1e-12 && q.x() <= 2 + 1e-12 && q.y() >= -1e-12 && q.y() <= 1 + 1e-12;
    worst = std::max({worst, inside ? std::min(dn, de) : 1.0, std::abs(q.z() + 1.5)});
  }
  EXPECT_LE(worst, 1e-9);
}

TEST(MinSnap, WaypointConstraintErrorsNameTheWaypoint) {
  WaypointParams p;
  p.waypoints_ned_m = {Vec3(0, 0, -1), Vec3(1, 0, -1), Vec3(1, 0, -1), Vec3(1, 1, -1)};
  EXPECT_TRUE(testing::ThrowsWithMessage<ConfigError>([&] { MinSnapTrajectory{p}; },
                                                      "waypoints_ned_m[2] repeats the one before"));
  p.waypoints_ned_m = {Vec3(0, 0, -1), Vec3(1, 0, -1), Vec3(1, 1, -1)};
  p.constraints.resize(3);
  p.constraints[1].stop = true;
  p.constraints[1].velocity_ned_mps = Vec3(1, 0, 0);
  EXPECT_TRUE(testing::ThrowsWithMessage<ConfigError>([&] { MinSnapTrajectory{p}; },
                                                      "waypoints_ned_m[1]: a velocity"));
  p.constraints[1] = WaypointConstraint{};
  p.constraints[0].velocity_ned_mps = Vec3(1, 0, 0);
  EXPECT_TRUE(testing::ThrowsWithMessage<ConfigError>([&] { MinSnapTrajectory{p}; },
                                                      "starts and ends at rest"));
  p.constraints.resize(2);
  EXPECT_TRUE(
      testing::ThrowsWithMessage<ConfigError>([&] { MinSnapTrajectory{p}; }, "one per waypoint"));
}

TEST(MinSnap, BadWaypointsAreRejected) {
  WaypointParams p;
  p.waypoints_ned_m = {Vec3(0, 0, -1)};
  EXPECT_TRUE(testing::ThrowsWithMessage<ConfigError>([&] { MinSnapTrajectory{p}; }, "at least 2"));
  p.waypoints_ned_m = {Vec3(0, 0, -1), Vec3(1, 0, -1)};
  p.segment_s = {1.0, 2.0};
  EXPECT_TRUE(
      testing::ThrowsWithMessage<ConfigError>([&] { MinSnapTrajectory{p}; }, "one per segment"));
  p.segment_s = {-1.0};
  EXPECT_TRUE(
      testing::ThrowsWithMessage<ConfigError>([&] { MinSnapTrajectory{p}; }, "segment_s[0]"));
  p.segment_s.clear();
  p.waypoints_ned_m = {Vec3(0, 0, -1), Vec3(0, 0, -1)};
  EXPECT_TRUE(testing::ThrowsWithMessage<ConfigError>([&] { MinSnapTrajectory{p}; }, "repeats"));
  p.waypoints_ned_m = {Vec3(0, 0, -1), Vec3(1, 0, -1)};
  p.heading.mode = HeadingProfile::Mode::kRotating;
  EXPECT_TRUE(testing::ThrowsWithMessage<ConfigError>([&] { MinSnapTrajectory{p}; }, "rotating"));
}

TEST(MinSnap, CoordinatesAndTimesBeyondAFlightsAreRefusedNotAsserted) {
  // 1e300 m overflowed the solve's time powers into an internal assertion (a SIGABRT from
  // `plan`, the Python interpreter killed); 1e10 m planned for minutes.
  using testing::ThrowsWithMessage;
  WaypointParams p;
  p.waypoints_ned_m = {Vec3(0, 0, -1), Vec3(1e300, 0, -1), Vec3(-1e300, 0, -1)};
  EXPECT_TRUE(ThrowsWithMessage<ConfigError>(
      [&] { MinSnapTrajectory{p}; },
      "waypoints_ned_m[1] = [1e+300, 0, -1] m is not allowed: every coordinate must be within "
      "+-1e5 m of the origin"));
  // Either sign, any axis; the limit itself is allowed.
  p.waypoints_ned_m = {Vec3(0, 0, -1), Vec3(0, 0, -1.00001e5)};
  EXPECT_TRUE(ThrowsWithMessage<ConfigError>([&] { MinSnapTrajectory{p}; }, "waypoints_ned_m[1]"));
  p.waypoints_ned_m = {Vec3(0, 0, -1), Vec3(0, -1e5, -1)};
  p.speed_mps = 10.0;
  EXPECT_NO_THROW(MinSnapTrajectory{p});
  // speed_mps giving a segment beyond 1e5 s (or below 1e-9 s) names the speed and the segment.
  p.speed_mps = 0.5;
  EXPECT_TRUE(ThrowsWithMessage<ConfigError>(
      [&] { MinSnapTrajectory{p}; },
      "speed_mps = 0.5 is not allowed: the 1e+05 m from waypoint 0 to 1 would take 2e+05 s"));
  p.speed_mps = 1e300;
  EXPECT_TRUE(ThrowsWithMessage<ConfigError>([&] { MinSnapTrajectory{p}; }, "would take 1e-295 s"));
  p.segment_s = {1e-10};
  EXPECT_TRUE(ThrowsWithMessage<ConfigError>(
      [&] { MinSnapTrajectory{p}; },
      "segment_s[0] = 1e-10 is not allowed: must be in [1e-9, 1e5] s"));
  p.segment_s = {1e-9};  // the shortest allowed: a path the check refuses, not the solver
  EXPECT_NO_THROW(MinSnapTrajectory{p});
}

}  // namespace
}  // namespace flatflight

namespace flatflight {
namespace {

WaypointParams square_with_headings(std::vector<double> psi) {
  WaypointParams p;
  p.waypoints_ned_m = {Vec3(0, 0, -1), Vec3(1, 0, -1), Vec3(1, 1, -1), Vec3(0, 1, -1)};
  p.heading.mode = HeadingProfile::Mode::kWaypoints;
  p.constraints.resize(4);
  for (std::size_t i = 0; i < 4; ++i) p.constraints[i].psi_rad = psi[i];
  p.constraints[2].stop = true;
  return p;
}

TEST(MinSnapHeading, PerWaypointHeadingsAreReachedTheShorterWayAndRestAtStops) {
  // 3.0 rad to -3.0 rad is a turn of +0.283 rad through south, not -6 rad back through north.
  const MinSnapTrajectory traj(square_with_headings({0.0, 3.0, -3.0, -1.5}));
  const auto& k = traj.knot_times_s();
  const double two_pi = 2.0 * std::numbers::pi;
  EXPECT_NEAR(traj.sample(k[0]).psi_rad, 0.0, 1e-12);
  EXPECT_NEAR(traj.sample(k[1]).psi_rad, 3.0, 1e-9);
  EXPECT_NEAR(traj.sample(k[2]).psi_rad, two_pi - 3.0, 1e-9);
  EXPECT_NEAR(traj.sample(k[3]).psi_rad, two_pi - 1.5, 1e-9);
  // Between 3.0 and 2 pi - 3.0 the heading never swings back below 3.0 by more than overshoot.
  double lowest = 10.0;
  for (double t = k[1]; t <= k[2]; t += 0.01) lowest = std::min(lowest, traj.sample(t).psi_rad);
  EXPECT_GT(lowest, 2.9);
  const FlatOutput stop = traj.sample(k[2]);
  EXPECT_NEAR(stop.psi_rate_radps, 0.0, 1e-9);
  EXPECT_NEAR(stop.psi_accel_radps2, 0.0, 1e-9);
  // The rate is continuous through a pass-through waypoint and is the derivative of psi.
  const double h = 1e-6;
  for (double t : {k[1] - 0.3, k[1], k[1] + 0.2, k[2] + 0.4}) {
    const FlatOutput a = traj.sample(t - h), b = traj.sample(t + h), y = traj.sample(t);
    EXPECT_NEAR(y.psi_rate_radps, (b.psi_rad - a.psi_rad) / (2 * h), 1e-6) << t;
    EXPECT_NEAR(y.psi_accel_radps2, (b.psi_rate_radps - a.psi_rate_radps) / (2 * h), 1e-5) << t;
  }
}

TEST(MinSnapHeading, HeadingModesAskForWhatTheyNeed) {
  auto p = square_with_headings({0.0, 1.0, 2.0, 3.0});
  p.constraints[1].psi_rad.reset();
  EXPECT_TRUE(testing::ThrowsWithMessage<ConfigError>([&] { MinSnapTrajectory{p}; },
                                                      "waypoints_ned_m[1] needs a psi_rad"));
  p = square_with_headings({0.0, 1.0, 2.0, 3.0});
  p.heading.mode = HeadingProfile::Mode::kConstant;
  EXPECT_TRUE(testing::ThrowsWithMessage<ConfigError>(
      [&] { MinSnapTrajectory{p}; },
      "waypoints_ned_m[0].psi_rad is only used with heading=waypoints"));
  p = square_with_headings({0.0, std::nan(""), 2.0, 3.0});
  EXPECT_TRUE(testing::ThrowsWithMessage<ConfigError>([&] { MinSnapTrajectory{p}; },
                                                      "waypoints_ned_m[1].psi_rad must be finite"));
}

}  // namespace
}  // namespace flatflight
