#include "flatflight/planning/min_snap_solver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <thread>

namespace flatflight {
namespace {

std::vector<MinSnapKnot> random_knots(std::mt19937_64& rng, std::size_t n, int columns) {
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  std::vector<MinSnapKnot> knots(n);
  for (std::size_t i = 0; i < n; ++i) {
    knots[i].value = KnotValues::Zero(4, columns);
    for (int c = 0; c < columns; ++c) knots[i].value(0, c) = u(rng);
    if (i == 0 || i + 1 == n) knots[i].fixed = {true, true, true};
  }
  return knots;
}

TEST(MinSnapSolver, OneSegmentAtRestIsTheSepticWithCost100800DSquaredOverT7) {
  std::vector<MinSnapKnot> knots(2);
  for (auto& k : knots) {
    k.value = KnotValues::Zero(4, 1);
    k.fixed = {true, true, true};
  }
  knots[1].value(0, 0) = 2.0;
  const double T = 3.0;
  const MinSnapSolution s = solve_min_snap(knots, {T});
  ASSERT_TRUE(s.ok);
  const double expected[8] = {0, 0, 0, 0, 35, -84, 70, -20};
  for (int j = 0; j < 8; ++j) EXPECT_NEAR(s.coeffs[0](j, 0), 2.0 * expected[j], 1e-10);
  EXPECT_NEAR(s.cost, 100800.0 * 4.0 / std::pow(T, 7), 1e-9 * s.cost);
  EXPECT_NEAR(s.cost_gradient[0], -7.0 * s.cost / T, 1e-9 * s.cost);
}

TEST(MinSnapSolver, TheCostGradientIsTheFiniteDifferenceOfTheOptimalCost) {
  // dJ*/dT_i = H_i (the header): checked against central differences of the optimal cost, with
  // pass-through knots, a fixed velocity and a stop.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> dur(0.5, 3.0);
  for (int trial = 0; trial < 10; ++trial) {
    auto knots = random_knots(rng, 6, 3);
    knots[2].fixed[0] = true;
    knots[2].value.row(1) << 0.3, -0.2, 0.1;
    knots[3].fixed = {true, true, true};
    std::vector<double> T(5);
    for (double& t : T) t = dur(rng);
    const MinSnapSolution s = solve_min_snap(knots, T);
    ASSERT_TRUE(s.ok);
    for (std::size_t i = 0; i < T.size(); ++i) {
      const double h = 1e-5 * T[i];
      auto Tp = T, Tm = T;
      Tp[i] += h;
      Tm[i] -= h;
      const double fd = (solve_min_snap(knots, Tp).cost - solve_min_snap(knots, Tm).cost) / (2 * h);
      EXPECT_NEAR(s.cost_gradient[i], fd, 1e-5 * std::abs(fd) + 1e-9) << trial << " " << i;
    }
  }
}

TEST(MinSnapSolver, ColumnsAreIndependentProblems) {
  // One 3-column solve equals three 1-column solves (the matrix is shared, the columns are not).
  std::mt19937_64 rng(3);
  const auto knots = random_knots(rng, 9, 3);
  const std::vector<double> T = {1, 2, 0.5, 1, 3, 1, 1, 0.7};
  const MinSnapSolution all = solve_min_snap(knots, T);
  for (int c = 0; c < 3; ++c) {
    std::vector<MinSnapKnot> one(knots.size());
    for (std::size_t i = 0; i < knots.size(); ++i) {
      one[i].fixed = knots[i].fixed;
      one[i].value = knots[i].value.col(c);
    }
    const MinSnapSolution s = solve_min_snap(one, T);
    for (std::size_t i = 0; i < T.size(); ++i)
      for (int j = 0; j < 8; ++j)
        EXPECT_NEAR(s.coeffs[i](j, 0), all.coeffs[i](j, c),
                    1e-9 * (1 + std::abs(s.coeffs[i](j, 0))));
  }
}

TEST(MinSnapSolver, ASolveIsTheSameAfterOthersOfOtherSizesOnItsThreadAndOnAnother) {
  // The scratch is kept between solves on a thread: a solve must not see what an earlier one
  // (longer, shorter, with other fixed derivatives or columns) left in it.
  std::mt19937_64 rng(11);
  const auto knots = random_knots(rng, 40, 3);
  const std::vector<double> T(39, 0.8);
  const MinSnapSolution first = solve_min_snap(knots, T);
  auto other = random_knots(rng, 120, 1);
  other[60].fixed = {true, true, true};
  ASSERT_TRUE(solve_min_snap(other, std::vector<double>(119, 0.3)).ok);
  ASSERT_TRUE(solve_min_snap(random_knots(rng, 3, 2), {1.0, 2.0}).ok);
  MinSnapSolution on_another;
  std::thread([&] { on_another = solve_min_snap(knots, T); }).join();
  for (const MinSnapSolution& again : {solve_min_snap(knots, T), on_another}) {
    ASSERT_TRUE(again.ok);
    EXPECT_EQ(again.cost, first.cost);
    for (std::size_t i = 0; i < T.size(); ++i) EXPECT_EQ(again.coeffs[i], first.coeffs[i]) << i;
  }
}

}  // namespace
}  // namespace flatflight
