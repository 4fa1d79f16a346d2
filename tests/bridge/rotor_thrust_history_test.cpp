#include "flatflight/bridge/rotor_thrust_history.h"

#include <gtest/gtest.h>

#include <cmath>

namespace flatflight::bridge {
namespace {

TEST(RotorThrustHistory, AStepThroughTheMotorsLagHasTheFirstOrderMeanExactly) {
  // Settled at 0.2, 0.4 sent at t = 1: over [1, 1 + h] the rotors make
  // 0.4 - 0.2 tau / h (1 - e^{-h/tau}), below the 0.4 sent.
  const double tau = 0.02, h = 0.05;
  RotorThrustHistory r(tau, 0.0, 1.0);
  for (int i = 0; i < 100; ++i) r.sent(0.01 * i, 0.2);
  for (int i = 0; i <= 5; ++i) r.sent(1.0 + 0.01 * i, 0.4);
  const double expected = 0.4 - 0.2 * tau / h * (1.0 - std::exp(-h / tau));
  EXPECT_NEAR(r.mean(1.0, 1.0 + h), expected, 1e-12);
  EXPECT_LT(r.mean(1.0, 1.0 + h), 0.4 - 0.05);  // the lag is not small at race speed
  EXPECT_NEAR(r.mean(0.5, 0.9), 0.2, 1e-12);    // settled
  // No lag: the held values' time average.
  RotorThrustHistory none(0.0, 0.0, 1.0);
  none.sent(0.0, 0.2);
  none.sent(0.03, 0.6);
  EXPECT_NEAR(none.mean(0.0, 0.05), (0.2 * 0.03 + 0.6 * 0.02) / 0.05, 1e-12);
}

TEST(RotorThrustHistory, AStateDelayedByLSeesTheThrustOfLBefore) {
  // A state stamped t shows the vehicle of t - L: its window is set against the thrust of
  // [t_a - L, t_b - L], the same numbers the undelayed history gives for that window.
  const double tau = 0.02, L = 0.03;
  RotorThrustHistory delayed(tau, L, 0.1), direct(tau, 0.0, 0.2);
  for (int i = 0; i < 300; ++i) {
    const double t = 0.01 * i, k = 0.3 + 0.1 * std::sin(7.0 * t);
    delayed.sent(t, k);
    direct.sent(t, k);
  }
  EXPECT_NEAR(delayed.mean(2.9, 2.95), direct.mean(2.9 - L, 2.95 - L), 1e-12);
  EXPECT_GT(std::abs(delayed.mean(2.9, 2.95) - direct.mean(2.9, 2.95)), 1e-3);
  // A window reaching before what is kept (horizon 0.1 s) or before the first record: none.
  EXPECT_LT(delayed.mean(2.5, 2.55), 0.0);
  RotorThrustHistory fresh(tau, 0.0, 0.1);
  fresh.sent(1.0, 0.3);
  EXPECT_LT(fresh.mean(0.9, 1.0), 0.0);
  // A time going back starts the history again.
  fresh.sent(0.5, 0.7);
  EXPECT_NEAR(fresh.mean(0.5, 0.6), 0.7, 1e-12);
}

}  // namespace
}  // namespace flatflight::bridge
