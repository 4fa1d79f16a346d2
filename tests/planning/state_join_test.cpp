#include "flatflight/planning/state_join.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "flatflight/core/trajectories.h"

namespace flatflight {
namespace {

FlatOutput rest_at(const Vec3& p, double psi) {
  FlatOutput y;
  y.p_ned_m = p;
  y.psi_rad = psi;
  return y;
}

TEST(StateJoin, TakesBothEndStatesUpToJerk) {
  const FigureEight eight({});
  const FlatOutput to = eight.sample(0.0);  // moving: v, a, j all non-zero somewhere
  const FlatOutput from = rest_at(Vec3(1.0, -2.0, 0.0), 0.3);
  const StateJoin join(from, to, 4.0);
  const FlatOutput a = join.sample(0.0), b = join.sample(4.0);
  EXPECT_LT((a.p_ned_m - from.p_ned_m).norm(), 1e-12);
  EXPECT_LT(a.v_ned_mps.norm() + a.a_ned_mps2.norm() + a.j_ned_mps3.norm(), 1e-12);
  EXPECT_LT((b.p_ned_m - to.p_ned_m).norm(), 1e-12);
  EXPECT_LT((b.v_ned_mps - to.v_ned_mps).norm(), 1e-12);
  EXPECT_LT((b.a_ned_mps2 - to.a_ned_mps2).norm(), 1e-12);
  EXPECT_LT((b.j_ned_mps3 - to.j_ned_mps3).norm(), 1e-11);
  EXPECT_NEAR(b.psi_rad - join.end_offset_rad(), to.psi_rad, 1e-12);
  EXPECT_NEAR(b.psi_rate_radps, to.psi_rate_radps, 1e-12);
  EXPECT_NEAR(a.psi_rate_radps, 0.0, 1e-12);
}

TEST(StateJoin, DerivativesAreThoseOfThePosition) {
  const FlatOutput from = rest_at(Vec3(0, 0, 0), 0.0);
  FlatOutput to = rest_at(Vec3(3, 1, -1.5), 1.0);
  to.v_ned_mps = Vec3(0.5, 0.2, 0.0);
  to.a_ned_mps2 = Vec3(0.0, 0.3, 0.1);
  const StateJoin join(from, to, 3.0);
  const double h = 1e-5;
  for (double t = 0.3; t < 3.0; t += 0.4) {
    const FlatOutput m = join.sample(t - h), c = join.sample(t), p = join.sample(t + h);
    EXPECT_LT(((p.p_ned_m - m.p_ned_m) / (2 * h) - c.v_ned_mps).norm(), 1e-7) << t;
    EXPECT_LT(((p.v_ned_mps - m.v_ned_mps) / (2 * h) - c.a_ned_mps2).norm(), 1e-7) << t;
    EXPECT_LT(((p.a_ned_mps2 - m.a_ned_mps2) / (2 * h) - c.j_ned_mps3).norm(), 1e-6) << t;
    EXPECT_LT(((p.j_ned_mps3 - m.j_ned_mps3) / (2 * h) - c.s_ned_mps4).norm(), 1e-5) << t;
    EXPECT_NEAR((p.psi_rad - m.psi_rad) / (2 * h), c.psi_rate_radps, 1e-7) << t;
  }
}

TEST(StateJoin, TurnsTheShorterWayAndHoldsOutside) {
  // From heading 3 rad to -3 rad: the short turn is +0.28 rad through south, not -6 rad.
  const StateJoin join(rest_at(Vec3::Zero(), 3.0), rest_at(Vec3(1, 0, 0), -3.0), 2.0);
  EXPECT_NEAR(join.sample(2.0).psi_rad, 2.0 * std::numbers::pi - 3.0, 1e-12);
  EXPECT_NEAR(join.end_offset_rad(), 2.0 * std::numbers::pi, 1e-12);
  const FlatOutput after = join.sample(5.0), before = join.sample(-1.0);
  EXPECT_LT((after.p_ned_m - Vec3(1, 0, 0)).norm(), 1e-12);
  EXPECT_EQ(after.v_ned_mps.norm(), 0.0);
  EXPECT_LT(before.p_ned_m.norm(), 1e-12);
}

TEST(StateJoin, ANegativeTurnTurnsNegativeAndStaysBetweenItsEnds) {
  // From 0.5 rad to 0.2 rad and from 3.0 to -3.1 (= 3.18, just past pi the other way round):
  // the first turns right by 0.3, the second left by 0.18; never beyond either end.
  for (const auto& [a, b, turn] :
       std::vector<std::array<double, 3>>{{0.5, 0.2, -0.3},
                                          {3.0, -3.1, 2.0 * std::numbers::pi - 6.1},
                                          {-3.0, 3.1, -(2.0 * std::numbers::pi - 6.1)}}) {
    const StateJoin join(rest_at(Vec3::Zero(), a), rest_at(Vec3(1, 0, 0), b), 2.0);
    EXPECT_NEAR(join.sample(2.0).psi_rad - a, turn, 1e-12) << a << " " << b;
    for (double t = 0.0; t <= 2.0; t += 0.01) {
      const double psi = join.sample(t).psi_rad;
      EXPECT_LE(std::min(a, a + turn) - 1e-12, psi) << t;
      EXPECT_LE(psi, std::max(a, a + turn) + 1e-12) << t;
    }
  }
}

TEST(StateJoin, JoinTimeIsTheShortestWithinTheLimits) {
  const FlatOutput from = rest_at(Vec3::Zero(), 0.0), to = rest_at(Vec3(4, 0, 0), 0.0);
  const JoinLimits lim{1.0, 1.0, 1.0};
  const double T = join_time_s(from, to, lim);
  // A rest-to-rest degree-7 join peaks at 35/16 d/T in speed: speed-bound, T >= 8.75 s.
  EXPECT_GE(T, 4.0 * 35.0 / 16.0);
  EXPECT_LE(T, 4.0 * 35.0 / 16.0 * 1.1);
  double vmax = 0.0;
  const StateJoin join(from, to, T);
  for (double t = 0; t <= T; t += T / 500) vmax = std::max(vmax, join.sample(t).v_ned_mps.norm());
  EXPECT_LE(vmax, 1.0 + 1e-9);
  EXPECT_GT(vmax, 0.9);
}

}  // namespace
}  // namespace flatflight
