// The PID, PID + feed-forward and SE(3) baselines: what each uses of the reference, signs, and
// the SE(3) controller's thrust projection.

#include "flatflight/core/pid_controller.h"

#include <gtest/gtest.h>

#include <cmath>

#include "flatflight/core/se3_controller.h"
#include "flatflight/core/trajectories.h"
#include "support/matchers.h"

namespace flatflight {
namespace {

ControlState on_reference(const Trajectory& t, double t_s) {
  return reference_state(t.sample(t_s));
}

TEST(PidController, WithFeedForwardOnTheReferenceItCommandsTheReferenceAcceleration) {
  const FigureEight traj(FigureEightParams{});
  const double t = 3.3, g = 9.80665;
  PidParams p;
  PidPositionController plain(VehicleParams{}, p, traj);
  p.feed_forward = true;
  PidPositionController ff(VehicleParams{}, p, traj);
  const FlatOutput y = traj.sample(t);
  const ControlOutput a = plain.step(t, on_reference(traj, t));
  const ControlOutput b = ff.step(t, on_reference(traj, t));
  // On the reference the feedback is zero: pid asks for hover, pid_ff for a - g e3 and psi'.
  EXPECT_TRUE(testing::AllNear(a.u.head<3>(), Vec3(0, 0, -g), 1e-12));
  EXPECT_TRUE(testing::AllNear(b.u.head<3>(), y.a_ned_mps2 - Vec3(0, 0, g), 1e-12));
  EXPECT_NEAR(b.u(3), y.psi_rate_radps, 1e-12);
}

TEST(PidController, ABodyNorthOfTheReferenceIsPushedSouth) {
  const Hover hover(HoverParams{});
  PidPositionController pid(VehicleParams{}, PidParams{}, hover);
  ControlState x = on_reference(hover, 0.0);
  x(0) += 0.1;  // 10 cm north of the reference
  const ControlOutput out = pid.step(0.0, x);
  EXPECT_NEAR(out.u(0), -PidParams{}.kp.x() * 0.1, 1e-12);
  EXPECT_GT(out.command.pitch_rad, 0.0);  // nose up: thrust tilted south
}

TEST(Se3Controller, ThrustIsProjectedOnTheMeasuredBodyAxis) {
  // Lee et al.: f = -A . R e3. Level on the reference the projection is the full ||A||; tilted
  // by 20 deg in roll it is ||A|| cos(20 deg) for a vertical A (hover).
  const Hover hover(HoverParams{});
  const VehicleParams v;
  Se3PositionController se3(v, PidParams{}, hover);
  const ControlState x = on_reference(hover, 0.0);
  const double level = se3.step_with_attitude(0.0, x, EulerAngles{}).command.thrust_N;
  EXPECT_NEAR(level, v.mass_kg * v.gravity_mps2, 1e-9);
  se3.reset();
  const double tilted =
      se3.step_with_attitude(0.0, x, EulerAngles{20.0 * kDegToRad, 0.0, 0.0}).command.thrust_N;
  EXPECT_NEAR(tilted, level * std::cos(20.0 * kDegToRad), 1e-9);
  // The desired attitude does not depend on the measured tilt: level for hover.
  se3.reset();
  const ControlOutput o = se3.step_with_attitude(0.0, x, EulerAngles{0.3, -0.2, 0.0});
  EXPECT_NEAR(o.command.roll_rad, 0.0, 1e-12);
  EXPECT_NEAR(o.command.pitch_rad, 0.0, 1e-12);
}

TEST(Se3Controller, DesiredAttitudeFacesTheReferenceHeading) {
  // b1d = (cos psi, sin psi, 0): accelerating along the heading direction is a pure pitch.
  CircleParams c;
  c.heading.mode = HeadingProfile::Mode::kConstant;
  c.heading.psi0_rad = 0.7;
  const Circle circle(c);
  Se3PositionController se3(VehicleParams{}, PidParams{}, circle);
  ControlState x = on_reference(circle, 0.0);
  x(6) = 0.7;
  x.head<2>() -= 0.2 * Eigen::Vector2d(std::cos(0.7), std::sin(0.7));  // behind, along psi
  const ControlOutput o = se3.step_with_attitude(0.0, x, EulerAngles{0.0, 0.0, 0.7});
  const FlatOutput y = circle.sample(0.0);
  // The feed-forward's own roll/pitch (the circle's centripetal acceleration) plus a forward
  // pitch for the position error: pitch more nose-down than the feed-forward alone.
  se3.reset();
  const ControlOutput on_ref =
      se3.step_with_attitude(0.0, on_reference(circle, 0.0), EulerAngles{0.0, 0.0, 0.7});
  EXPECT_LT(o.command.pitch_rad, on_ref.command.pitch_rad - 0.05);
  EXPECT_NEAR(o.command.roll_rad, on_ref.command.roll_rad, 0.02);
  (void)y;
}

}  // namespace
}  // namespace flatflight
