#include "flatflight/core/tracking_controller.h"

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <random>

#include "flatflight/core/errors.h"
#include "flatflight/core/full_flatness_map.h"
#include "flatflight/core/pid_controller.h"
#include "flatflight/core/rotation.h"
#include "flatflight/core/trajectories.h"
#include "support/matchers.h"

// Counts every heap allocation made by this test binary.
namespace {
std::atomic<long> g_allocations{0};
}
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
// gcc takes the replaced pair for a mismatch: operator new above allocates with malloc.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace flatflight {
namespace {
using testing::AllNear;

FigureEight rotating_eight() {
  FigureEightParams p;
  p.heading.mode = HeadingProfile::Mode::kRotating;
  return FigureEight(p);
}

TEST(TrackingController, StepDoesNotAllocate) {
  const FigureEight traj = rotating_eight();
  TrackingController c(VehicleParams{}, ControllerParams{}, traj);
  PidParams pid;
  PidPositionController b(VehicleParams{}, pid, traj);
  ControlState x = reference_state(traj.sample(0.0));
  const long before = g_allocations.load();
  double sum = 0.0;
  for (int i = 0; i < 2000; ++i) {
    x(0) += 1e-4;
    sum += c.step(i * 0.01, x).command.thrust_N + b.step(i * 0.01, x).command.thrust_N;
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_GT(sum, 0.0);
}

TEST(TrackingController, OnTheReferenceItCommandsTheFeedForward) {
  const FigureEight traj = rotating_eight();
  ControllerParams p;  // no lead: the paper's method
  const VehicleParams v;
  TrackingController c(v, p, traj);
  for (double t : {0.0, 3.0, 7.7}) {
    const FlatOutput y = traj.sample(t);
    const ControlOutput out = c.step(t, reference_state(y));
    const FeedForward ff = feed_forward(y, v.mass_kg, v.gravity_mps2);
    EXPECT_NEAR(out.command.thrust_N, ff.command.thrust_N, 1e-9);
    EXPECT_NEAR(out.command.roll_rad, ff.command.roll_rad, 1e-12);
    EXPECT_NEAR(out.command.pitch_rad, ff.command.pitch_rad, 1e-12);
    EXPECT_NEAR(out.command.yaw_rate_radps, ff.command.yaw_rate_radps, 1e-12);
    EXPECT_TRUE(AllNear(out.error, ControlState::Zero(), 1e-15));
  }
}

TEST(TrackingController, FeedbackPushesTowardsTheReference) {
  HoverParams hp;
  const Hover traj(hp);
  TrackingController c(VehicleParams{}, ControllerParams{}, traj);
  ControlState x = reference_state(traj.sample(0.0));
  x(0) -= 0.5;  // half a metre south of the target: accelerate north, i.e. pitch nose down
  EXPECT_LT(c.step(0.0, x).command.pitch_rad, 0.0);
  c.reset();
  x = reference_state(traj.sample(0.0));
  x(2) += 0.5;  // too low: more thrust than hover
  EXPECT_GT(c.step(0.0, x).command.thrust_N, VehicleParams{}.mass_kg * 9.80665);
}

TEST(TrackingController, HeadingErrorIsWrappedAcrossPi) {
  HoverParams hp;
  hp.heading.psi0_rad = kPi - 0.01;
  const Hover traj(hp);
  TrackingController c(VehicleParams{}, ControllerParams{}, traj);
  ControlState x = reference_state(traj.sample(0.0));
  x(6) = -kPi + 0.01;  // 0.02 rad past the reference, across the wrap
  const ControlOutput out = c.step(0.0, x);
  EXPECT_NEAR(out.error(6), 0.02, 1e-12);
  EXPECT_LT(out.command.yaw_rate_radps, 0.0);
  EXPECT_GT(out.command.yaw_rate_radps, -0.2);
  // Many turns of unwrapped measurement give the same command.
  x(6) += 20 * kPi;
  c.reset();
  EXPECT_NEAR(c.step(0.0, x).error(6), 0.02, 1e-9);
}

TEST(TrackingController, IntegratorIsClampedAndFrozenWhenSaturated) {
  HoverParams hp;
  const Hover traj(hp);
  ControllerParams p;
  TrackingController c(VehicleParams{}, p, traj);
  ControlState x = reference_state(traj.sample(0.0));
  x(0) += 0.05;  // small steady error, unsaturated
  for (int i = 0; i < 10000; ++i) c.step(i * 0.01, x);
  EXPECT_NEAR(std::abs(c.integrator()(0)), p.integrator_limit_position(0), 1e-12);
  // A huge error saturates tilt: the integrator must not move.
  c.reset();
  x(0) += 50.0;
  c.step(0.0, x);
  const ControlOutput out = c.step(0.01, x);
  EXPECT_TRUE(out.flags & kTiltSaturated);
  const double held = c.integrator()(0);
  c.step(0.02, x);
  EXPECT_EQ(c.integrator()(0), held);
}

TEST(TrackingController, AReportedMixerSaturationFreezesTheIntegratorsAndIsFlagged) {
  const Hover traj(HoverParams{});
  TrackingController c(VehicleParams{}, ControllerParams{}, traj);
  ControlState x = reference_state(traj.sample(0.0));
  x(0) += 0.01;
  c.step(0.0, x);
  c.step(0.01, x);
  const Vec4 before = c.integrator();
  c.report_actuator_saturation(true);
  const ControlOutput out = c.step(0.02, x);
  EXPECT_TRUE(out.flags & kActuatorSaturated);
  EXPECT_TRUE(out.saturated());
  EXPECT_EQ(c.integrator()(0), before(0));
  c.report_actuator_saturation(false);
  EXPECT_FALSE(c.step(0.03, x).flags & kActuatorSaturated);
  c.step(0.04, x);  // the step after an unsaturated one integrates again
  EXPECT_NE(c.integrator()(0), before(0));
}

ControllerParams rates_mode() {
  ControllerParams p;
  p.output = CommandMode::kRates;
  return p;
}

TEST(TrackingController, RatesModeTurnsTheBodyTowardsTheCommandedAttitude) {
  // Hovering level but measured rolled right by 0.2 rad: the body-rate command rolls left
  // (negative p); pitched up: negative q; yawed right of the reference: negative r.
  const Hover traj(HoverParams{});
  TrackingController c(VehicleParams{}, rates_mode(), traj);
  const ControlState x = reference_state(traj.sample(0.0));
  const ControlOutput roll = c.step_with_attitude(0.0, x, EulerAngles{0.2, 0.0, 0.0});
  EXPECT_EQ(roll.command.mode, CommandMode::kRates);
  EXPECT_LT(roll.command.omega_b_radps.x(), 0.0);
  EXPECT_NEAR(roll.command.omega_b_radps.x(), -2.0 * 8.0 * std::sin(0.1), 1e-9);
  EXPECT_LT(c.step_with_attitude(0.01, x, EulerAngles{0.0, 0.2, 0.0}).command.omega_b_radps.y(),
            0.0);
  EXPECT_LT(c.step_with_attitude(0.02, x, EulerAngles{0.0, 0.0, 0.2}).command.omega_b_radps.z(),
            0.0);
  EXPECT_TRUE(c.step_with_attitude(0.03, x, EulerAngles{}).command.torque_b_Nm.isZero());
}

// A 3 m figure eight of the given lap, rotating heading; a vehicle whose limits it never meets.
FigureEight small_rotating_eight(double lap_s) {
  FigureEightParams fp;
  fp.alpha_m = 3.0;
  fp.beta_m = 3.0;
  fp.lap_s = lap_s;
  fp.heading.mode = HeadingProfile::Mode::kRotating;
  return FigureEight(fp);
}
VehicleParams unclamped_vehicle() {
  VehicleParams v;
  v.max_tilt_rad = 1.2;
  v.max_body_rate_radps = 50.0;
  v.max_yaw_rate_radps = 50.0;
  v.max_thrust_N = 100.0;
  return v;
}

TEST(TrackingController, RatesModeSendsTheReferencesAngularVelocityWhateverTheAttitude) {
  // With the attitude gains near zero the rate command is the feed-forward alone: the same
  // physical angular velocity as the reference's, expressed in the body as it is measured
  // (here turned 0.5 rad in yaw and 0.3 rad in roll away from the reference attitude).
  const FigureEight traj = small_rotating_eight(8.0);
  ControllerParams p = rates_mode();
  p.rates_tilt_gain_per_s = 1e-3;
  p.rates_yaw_gain_per_s = 1e-3;
  const VehicleParams v = unclamped_vehicle();
  TrackingController c(v, p, traj);
  const double t = 1.3;
  const FlatOutput y = traj.sample(t);
  const FullFeedForward ff = full_feed_forward(y, v.mass_kg, v.gravity_mps2, v.inertia_b_kgm2);
  const EulerAngles ref = euler_from_rotation(ff.R_ib);
  const EulerAngles measured{ref.roll_rad + 0.3, ref.pitch_rad, ref.yaw_rad + 0.5};
  const ControlOutput out = c.step_with_attitude(t, reference_state(y), measured);
  const Vec3 w_ned_cmd = rotation_ib(measured) * out.command.omega_b_radps;
  const Vec3 w_ned_ref = ff.R_ib * ff.omega_b_radps;
  ASSERT_GT(w_ned_ref.norm(), 0.5);
  EXPECT_TRUE(AllNear(w_ned_cmd, w_ned_ref, 3e-3));  // the gains' 1e-3 rad/s leave the rest
}

TEST(TrackingController, RatesLeadAddsTheAngularAccelerationOfTheTorqueFeedForward) {
  // On the reference, measured at the reference attitude: the rates interface carries no torque,
  // so rates_lead_s = L adds L J^-1 (tau - w x J w), the angular acceleration the torque
  // feed-forward (attitude_rates, at the same state) stands for; a rate loop of gain 1/L turns
  // that back into the torque. Along the reference's own angular acceleration, and linear in L.
  const FigureEight traj = small_rotating_eight(4.0);
  const VehicleParams v = unclamped_vehicle();
  ControllerParams ar;
  ar.output = CommandMode::kAttitudeRates;
  TrackingController with_torque(v, ar, traj);
  const double t = 2.1;
  const FlatOutput y = traj.sample(t);
  const FullFeedForward ff = full_feed_forward(y, v.mass_kg, v.gravity_mps2, v.inertia_b_kgm2);
  const EulerAngles attitude = euler_from_rotation(ff.R_ib);
  const Command reference = with_torque.step_with_attitude(t, reference_state(y), attitude).command;
  const Mat3& J = v.inertia_b_kgm2;
  const Vec3 alpha = J.inverse() * (reference.torque_b_Nm -
                                    reference.omega_b_radps.cross(J * reference.omega_b_radps));
  ASSERT_GT(alpha.norm(), 0.5);  // the eight's roll and pitch accelerate
  Vec3 rates[3];
  for (int i = 0; i < 3; ++i) {
    ControllerParams p = rates_mode();
    p.rates_lead_s = 0.02 * i;
    TrackingController c(v, p, traj);
    const Command cmd = c.step_with_attitude(t, reference_state(y), attitude).command;
    EXPECT_TRUE(cmd.torque_b_Nm.isZero());
    rates[i] = cmd.omega_b_radps;
  }
  EXPECT_TRUE(AllNear(rates[1] - rates[0], 0.02 * alpha, 1e-9));
  EXPECT_TRUE(AllNear(rates[2] - rates[0], 0.04 * alpha, 1e-9));
}

TEST(TrackingController, BodyRateCommandsAreClampedFlaggedAndFreezeTheIntegrators) {
  const Hover traj(HoverParams{});
  VehicleParams v;
  v.max_body_rate_radps = 0.5;
  TrackingController c(v, rates_mode(), traj);
  ControlState x = reference_state(traj.sample(0.0));
  x(0) += 0.01;
  c.step_with_attitude(0.0, x, EulerAngles{0.5, 0.0, 0.0});
  const ControlOutput out = c.step_with_attitude(0.01, x, EulerAngles{0.5, 0.0, 0.0});
  EXPECT_TRUE(out.flags & kBodyRateSaturated);
  EXPECT_NEAR(std::abs(out.command.omega_b_radps.x()), 0.5, 1e-12);
  const Vec4 before = c.integrator();
  c.step_with_attitude(0.02, x, EulerAngles{0.5, 0.0, 0.0});
  EXPECT_EQ(c.integrator()(0), before(0));
}

TEST(TrackingController, WithTheDisturbanceEstimateAStepDoesNotAllocate) {
  // (What the estimate finds is tested where a plant answers the commands:
  // disturbance_observer_test.cpp and tests/sim/disturbance_flight_test.cpp.)
  const FigureEight traj = rotating_eight();
  ControllerParams p;
  p.output = CommandMode::kAttitudeRates;
  p.disturbance.enabled = true;
  const VehicleParams v;
  TrackingController c(v, p, traj);
  const long before = g_allocations.load();
  for (int k = 0; k <= 300; ++k) {
    const double t = 0.01 * k;
    const FlatOutput y = traj.sample(t);
    const FullFeedForward ff = full_feed_forward(y, v.mass_kg, v.gravity_mps2, v.inertia_b_kgm2);
    const ControlOutput out = c.step_with_attitude(t, reference_state(y),
                                                   euler_from_rotation(ff.q_ib.toRotationMatrix()));
    ASSERT_TRUE(std::isfinite(out.command.thrust_N));
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
}

TEST(TrackingController, AttitudeRatesModeSendsTheFullFeedForwardOnTheReference) {
  const FigureEight traj = rotating_eight();
  ControllerParams p;
  p.output = CommandMode::kAttitudeRates;
  const VehicleParams v;
  TrackingController c(v, p, traj);
  const long before = g_allocations.load();
  for (double t : {0.0, 3.0, 7.7}) {
    const FlatOutput y = traj.sample(t);
    const ControlOutput out = c.step(t, reference_state(y));
    const FullFeedForward ff = full_feed_forward(y, v.mass_kg, v.gravity_mps2, v.inertia_b_kgm2);
    EXPECT_NEAR(out.command.thrust_N, ff.thrust_N, 1e-9);
    EXPECT_LE(out.command.q_ib.angularDistance(ff.q_ib), 1e-12);
    EXPECT_TRUE(AllNear(out.command.omega_b_radps, ff.omega_b_radps, 1e-12));
    EXPECT_TRUE(AllNear(out.command.torque_b_Nm, ff.torque_b_Nm, 1e-12));
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
}

TEST(TrackingController, HeadingIntegratorFreezesWhileTheYawRateSaturates) {
  // A 3 rad heading error asks for more than max_yaw_rate_radps: the heading integrator stops,
  // the position integrators (nothing saturated there) go on.
  const Hover traj(HoverParams{});
  TrackingController c(VehicleParams{}, ControllerParams{}, traj);
  ControlState x = reference_state(traj.sample(0.0));
  x(6) = 3.0;
  x(0) += 0.01;
  c.step(0.0, x);
  const ControlOutput out = c.step(0.01, x);
  ASSERT_TRUE(out.flags & kYawRateSaturated);
  const Vec4 before = c.integrator();
  c.step(0.02, x);
  EXPECT_EQ(c.integrator()(3), before(3));
  EXPECT_NE(c.integrator()(0), before(0));
}

TEST(TrackingController, SmallAngleMapFlagsItsClamps) {
  const Hover traj(HoverParams{});
  ControllerParams p;
  p.inverse_map = ControllerParams::InverseMap::kSmallAngleZeroYaw;
  TrackingController c(VehicleParams{}, p, traj);
  ControlState x = reference_state(traj.sample(0.0));
  x(1) += 50.0;  // far east: the roll command clamps at the tilt limit
  x(6) = 3.0;    // and the yaw rate at its limit
  const ControlOutput out = c.step(0.0, x);
  EXPECT_TRUE(out.flags & kTiltSaturated);
  EXPECT_TRUE(out.flags & kYawRateSaturated);
  EXPECT_NEAR(std::abs(out.command.roll_rad), VehicleParams{}.max_tilt_rad, 1e-12);
  // A case where only the small-angle map's own clamp acts: 1 m low and 2 m east of the
  // reference the acceleration is within the tilt and thrust limits (no flag from
  // limit_thrust_acceleration), but u_e / g = 1.27 rad is past the 35 deg limit.
  TrackingController d(VehicleParams{}, p, traj);
  ControlState y = reference_state(traj.sample(0.0));
  y(1) += 2.0;
  y(2) += 1.0;
  const ControlOutput own = d.step(0.0, y);
  EXPECT_GT(std::abs(own.u(1)) / 9.80665, VehicleParams{}.max_tilt_rad);
  EXPECT_TRUE(own.flags & kTiltSaturated);
  EXPECT_NEAR(std::abs(own.command.roll_rad), VehicleParams{}.max_tilt_rad, 1e-12);
}

TEST(TrackingController, NeverEmitsNaNAndRespectsLimits) {
  const FigureEight traj = rotating_eight();
  const VehicleParams v;
  TrackingController c(v, ControllerParams{}, traj);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> big(0.0, 30.0);
  for (int i = 0; i < 20000; ++i) {
    ControlState x;
    for (int k = 0; k < 7; ++k) x(k) = big(rng);
    const ControlOutput out = c.step(i * 0.01, x);
    ASSERT_TRUE(std::isfinite(out.command.thrust_N) && std::isfinite(out.command.roll_rad) &&
                std::isfinite(out.command.pitch_rad) && std::isfinite(out.command.yaw_rate_radps));
    EXPECT_LE(out.command.thrust_N, v.max_thrust_N + 1e-9);
    EXPECT_GE(out.command.thrust_N, v.min_thrust_N - 1e-9);
    EXPECT_LE(std::acos(std::cos(out.command.roll_rad) * std::cos(out.command.pitch_rad)),
              v.max_tilt_rad + 1e-9);
    EXPECT_LE(std::abs(out.command.yaw_rate_radps), v.max_yaw_rate_radps + 1e-12);
  }
}

TEST(TrackingController, NonFiniteMeasurementHoldsTheLastCommand) {
  const FigureEight traj = rotating_eight();
  TrackingController c(VehicleParams{}, ControllerParams{}, traj);
  PidPositionController pid(VehicleParams{}, PidParams{}, traj);
  ControlState x = reference_state(traj.sample(0.0));
  const Command good = c.step(0.0, x).command;
  pid.step(0.0, x);
  x(3) = std::nan("");
  for (PositionController* ctrl :
       {static_cast<PositionController*>(&c), static_cast<PositionController*>(&pid)}) {
    const ControlOutput out = ctrl->step(0.01, x);
    EXPECT_TRUE(out.flags & kInvalidMeasurement);
    EXPECT_TRUE(std::isfinite(out.command.thrust_N) && std::isfinite(out.command.roll_rad));
  }
  EXPECT_EQ(c.step(0.02, x).command.thrust_N, good.thrust_N);
  EXPECT_TRUE(c.integrator().allFinite());
  // It recovers on the next finite measurement.
  EXPECT_FALSE(c.step(0.04, reference_state(traj.sample(0.04))).flags & kInvalidMeasurement);
}

TEST(TrackingController, FreeFallCommandIsDetected) {
  HoverParams hp;
  const Hover traj(hp);
  VehicleParams v;
  v.min_thrust_N = 0.0;  // lets the limiter pass a zero thrust request through
  TrackingController c(v, ControllerParams{}, traj);
  ControlState x = reference_state(traj.sample(0.0));
  x(5) = -20.0;  // climbing so fast that the feedback asks for no thrust at all
  const ControlOutput out = c.step(0.0, x);
  EXPECT_TRUE(out.flags & kFreeFallCommand);
  EXPECT_TRUE(std::isfinite(out.command.roll_rad));
  EXPECT_EQ(out.command.thrust_N, 0.0);
}

TEST(TrackingController, BadParametersAreRejected) {
  const FigureEight traj = rotating_eight();
  VehicleParams v;
  v.mass_kg = -1.0;
  EXPECT_TRUE(testing::ThrowsWithMessage<ConfigError>(
      [&] { TrackingController(v, ControllerParams{}, traj); }, "mass_kg"));
  ControllerParams p;
  p.r_yaw_rate = 0.0;
  EXPECT_TRUE(testing::ThrowsWithMessage<ConfigError>(
      [&] { TrackingController(VehicleParams{}, p, traj); }, "r_yaw_rate"));
}

TEST(TrackingLqrCache, GivesTheDesignAgainOnlyForTheSameWeights) {
  TrackingLqrCache cache;
  const ControllerParams p;
  const LqrResult fresh = design_tracking_lqr(p);
  EXPECT_EQ(cache.design(p).K, fresh.K);
  EXPECT_FALSE(cache.reused());
  EXPECT_EQ(cache.design(p).K, fresh.K);
  EXPECT_TRUE(cache.reused());
  // What the design does not read leaves it reused.
  ControllerParams limits = p;
  limits.integrator_limit_position *= 3.0;
  limits.tilt_lead_s = 0.1;
  EXPECT_EQ(cache.design(limits).K, fresh.K);
  EXPECT_TRUE(cache.reused());
  // One weight one ulp away, in Q and in R: designed again.
  ControllerParams q = p;
  q.q_position_integral.z() = std::nextafter(q.q_position_integral.z(), 100.0);
  const LqrResult other = design_tracking_lqr(q);
  EXPECT_EQ(cache.design(q).K, other.K);
  EXPECT_FALSE(cache.reused());
  ControllerParams r = q;
  r.r_yaw_rate = 4.0;
  EXPECT_EQ(cache.design(r).K, design_tracking_lqr(r).K);
  EXPECT_FALSE(cache.reused());
  EXPECT_NE(design_tracking_lqr(r).K, other.K);
  // A refused design throws as design_tracking_lqr does; the stored one stays.
  ControllerParams bad = r;
  bad.r_acceleration.x() = 0.0;
  EXPECT_THROW(cache.design(bad), LqrError);
  EXPECT_FALSE(cache.reused());
  EXPECT_THROW(cache.design(bad), LqrError);  // never stored
  EXPECT_EQ(cache.design(r).K, design_tracking_lqr(r).K);
  EXPECT_TRUE(cache.reused());
  // A controller built through the cache flies the cached gain.
  const FigureEight traj = rotating_eight();
  const TrackingController c(VehicleParams{}, r, traj, &cache);
  EXPECT_TRUE(cache.reused());
  EXPECT_EQ(c.design().K, design_tracking_lqr(r).K);
}

}  // namespace
}  // namespace flatflight
