#include "flatflight/core/latency_compensation.h"

#include <gtest/gtest.h>

#include "flatflight/core/errors.h"
#include "flatflight/core/trajectories.h"
#include "support/matchers.h"

namespace flatflight {
namespace {

// Records what it was given.
class Recorder final : public PositionController {
 public:
  ControlState seen = ControlState::Zero();
  ControlOutput step(double, const ControlState& x) override {
    seen = x;
    return {};
  }
  void reset() override {}
};

TEST(LatencyCompensation, MovesTheMeasurementForwardByWhatTheReferenceDid) {
  CircleParams c;
  c.radius_m = 2.0;
  c.period_s = 4.0;
  c.heading.mode = HeadingProfile::Mode::kRotating;
  c.heading.psi0_rad = 3.1;  // the heading crosses +-pi within the latency below
  const Circle circle(c);
  auto inner = std::make_unique<Recorder>();
  Recorder* rec = inner.get();
  LatencyCompensatedController lc(std::move(inner), circle, 0.05);
  // A measurement that is exactly the reference 50 ms ago becomes the reference now.
  const double t = 0.02;
  ControlState x = reference_state(circle.sample(t - 0.05));
  lc.step(t, x);
  const ControlState now = reference_state(circle.sample(t));
  EXPECT_LE((rec->seen.head<6>() - now.head<6>()).norm(), 1e-12);
  EXPECT_NEAR(wrap_angle(rec->seen(6) - now(6)), 0.0, 1e-12);
  EXPECT_NEAR(rec->seen(6) - x(6), 2 * kPi / 4.0 * 0.05, 1e-12);  // turned 0.0785 rad, not -2 pi
  // An offset from the reference is kept: the controller still sees the tracking error.
  x(0) += 0.3;
  lc.step(t, x);
  EXPECT_NEAR(rec->seen(0) - now(0), 0.3, 1e-12);
  // Zero latency passes the state through; a bad value is refused naming the key.
  LatencyCompensatedController none(std::make_unique<Recorder>(), circle, 0.0);
  EXPECT_TRUE(testing::ThrowsWithMessage<ConfigError>(
      [&] { LatencyCompensatedController(std::make_unique<Recorder>(), circle, -0.01); },
      "controller.latency_compensation_s = -0.010000 is not allowed"));
}

}  // namespace
}  // namespace flatflight
