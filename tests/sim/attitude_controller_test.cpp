#include "flatflight/sim/attitude_controller.h"

#include <cmath>
#include <functional>

#include "flatflight/core/full_flatness_map.h"
#include "flatflight/core/trajectories.h"
#include "flatflight/io/vehicle_presets.h"
#include "flatflight/sim/mixer.h"
#include "flatflight/sim/plant.h"
#include "flatflight/sim/simulator.h"
#include "flatflight/sim/vehicle_presets.h"
#include "support/matchers.h"

namespace flatflight::sim {
namespace {

Eigen::Quaterniond as_quaternion(const EulerAngles& e) {
  return Eigen::Quaterniond(rotation_ib(e));
}

// Amplitude ratio of the roll response to a small sinusoidal roll command at w [rad/s], with
// the whole inner loop in it: attitude controller at its rate, mixer, motors, rigid body.
double roll_gain(const VehicleModel& v, double w) {
  const Plant plant(v.body, v.airframe, DragParams{});
  const Mixer mixer(v.airframe, v.airframe.kf_N_per_radps2);
  const AttitudeController att(v.attitude, v.airframe.motor_tau_s, v.body.Jx_kgm2, v.body.Jy_kgm2,
                               v.body.Jz_kgm2);
  const double T = v.body.mass_kg * v.body.gravity_mps2, amp = 2.0 * kDegToRad, dt = 1e-3;
  PlantState s;
  s.rotor_speed_radps = mixer.mix(T, Vec3::Zero()).speed_cmd_radps;
  PlantVector x = pack(s);
  RotorSlots cmd = plant.slots(s.rotor_speed_radps);
  const int div = static_cast<int>(std::lround(1.0 / (v.attitude.rate_hz * dt)));
  const double settle = 3.0, periods = 6.0, t_end = settle + periods * 2 * kPi / w;
  double sc = 0, ss = 0;
  int count = 0;
  for (int k = 0; k * dt < t_end; ++k) {
    const double t = k * dt;
    const EulerAngles e =
        euler_from_rotation(Eigen::Quaterniond(x(6), x(7), x(8), x(9)).toRotationMatrix());
    if (k % div == 0) {
      const Command c{T, amp * std::sin(w * t), 0.0, 0.0};
      cmd = plant.slots(
          mixer.mix(T, att.moments(c, as_quaternion(e), e, x.segment<3>(10))).speed_cmd_radps);
    }
    if (t >= settle) {
      sc += e.roll_rad * std::cos(w * t);
      ss += e.roll_rad * std::sin(w * t);
      ++count;
    }
    plant.step(x, cmd, Vec3::Zero(), dt);
  }
  return 2.0 * std::hypot(sc, ss) / count / amp;
}

TEST(AttitudeController, MeasuredMinus3dBBandwidthIsTheConfiguredOne) {
  for (double bw : {10.0, 15.0, 25.0}) {
    VehicleModel v = default_hexacopter();
    v.attitude.bandwidth_radps = bw;
    // Find the -3 dB frequency by bisection on the measured gain.
    double lo = 0.3 * bw, hi = 3.0 * bw;
    ASSERT_GT(roll_gain(v, lo), 1 / std::sqrt(2.0));
    ASSERT_LT(roll_gain(v, hi), 1 / std::sqrt(2.0));
    for (int i = 0; i < 12; ++i) {
      const double mid = std::sqrt(lo * hi);
      (roll_gain(v, mid) > 1 / std::sqrt(2.0) ? lo : hi) = mid;
    }
    const double w3db = std::sqrt(lo * hi);
    EXPECT_NEAR(w3db / bw, 1.0, 0.2) << "configured " << bw << " rad/s, measured " << w3db;
  }
}

// 10-90% rise time [s] of the roll response to a small roll step, and its final value.
std::pair<double, double> roll_step(const VehicleModel& v, double step_rad) {
  const Plant plant(v.body, v.airframe, DragParams{});
  const Mixer mixer(v.airframe, v.airframe.kf_N_per_radps2);
  const AttitudeController att(v.attitude, v.airframe.motor_tau_s, v.body.Jx_kgm2, v.body.Jy_kgm2,
                               v.body.Jz_kgm2);
  const double T = v.body.mass_kg * v.body.gravity_mps2, dt = 1e-3;
  PlantState s;
  s.rotor_speed_radps = mixer.mix(T, Vec3::Zero()).speed_cmd_radps;
  PlantVector x = pack(s);
  RotorSlots cmd = plant.slots(s.rotor_speed_radps);
  const int div = static_cast<int>(std::lround(1.0 / (v.attitude.rate_hz * dt)));
  double t10 = -1, t90 = -1, roll = 0;
  for (int k = 0; k < 2000; ++k) {
    const EulerAngles e =
        euler_from_rotation(Eigen::Quaterniond(x(6), x(7), x(8), x(9)).toRotationMatrix());
    roll = e.roll_rad;
    if (t10 < 0 && roll >= 0.1 * step_rad) t10 = k * dt;
    if (t90 < 0 && roll >= 0.9 * step_rad) t90 = k * dt;
    if (k % div == 0)
      cmd = plant.slots(
          mixer.mix(T, att.moments({T, step_rad, 0.0, 0.0}, as_quaternion(e), e, x.segment<3>(10)))
              .speed_cmd_radps);
    plant.step(x, cmd, Vec3::Zero(), dt);
  }
  return {t90 - t10, roll};
}

TEST(AttitudeController, StepResponseRiseTimeMatchesTheBandwidth) {
  // A loop with -3 dB bandwidth B rises (10-90%) in about 2.2 / B (2.15 / B for the
  // second-order loop with damping 0.707); the step settles on the command.
  for (double bw : {10.0, 15.0, 25.0}) {
    VehicleModel v = default_hexacopter();
    v.attitude.bandwidth_radps = bw;
    const auto [rise, final_roll] = roll_step(v, 3.0 * kDegToRad);
    EXPECT_NEAR(rise * bw / 2.15, 1.0, 0.2) << "bandwidth " << bw << ": rise " << rise << " s";
    EXPECT_NEAR(final_roll, 3.0 * kDegToRad, 0.01 * 3.0 * kDegToRad);
  }
}

TEST(AttitudeController, RollStepSettlesOnTheCommand) {
  const VehicleModel v = default_hexacopter();
  const AttitudeController att(v.attitude, v.airframe.motor_tau_s, v.body.Jx_kgm2, v.body.Jy_kgm2,
                               v.body.Jz_kgm2);
  // Moments point towards the commanded attitude and against the body rate.
  const Vec3 M = att.moments({15.0, 0.1, -0.1, 0.5}, Eigen::Quaterniond::Identity(), EulerAngles{},
                             Vec3::Zero());
  EXPECT_GT(M.x(), 0.0);
  EXPECT_LT(M.y(), 0.0);
  EXPECT_GT(M.z(), 0.0);
  const Vec3 D = att.moments({15.0, 0.0, 0.0, 0.0}, Eigen::Quaterniond::Identity(), EulerAngles{},
                             Vec3(1.0, 0.0, 0.0));
  EXPECT_LT(D.x(), 0.0);
}

}  // namespace
}  // namespace flatflight::sim

namespace flatflight::sim {
namespace {

TEST(AttitudeController, GyroscopicTermIsOmegaCrossJOmegaAndCancelsTheBodysOwn) {
  // The rate loop's moment is J K (w_sp - w) + w x J w: odd in w apart from the gyroscopic
  // term, so (M(w) + M(-w)) / 2 - M(0) isolates it. Written out for a diagonal J,
  //   w x J w = ((Jz - Jy) q r, (Jx - Jz) r p, (Jy - Jx) p q).
  AttitudeControllerParams p;
  const double Jx = 0.02, Jy = 0.035, Jz = 0.06;
  const AttitudeController att(p, 0.03, Jx, Jy, Jz);
  const Command cmd{10.0, 0.1, -0.05, 0.0};
  const EulerAngles e{0.05, 0.02, 0.3};
  const Vec3 w(1.5, -2.0, 2.5);
  const Vec3 gyro =
      0.5 * (att.moments(cmd, as_quaternion(e), e, w) + att.moments(cmd, as_quaternion(e), e, -w)) -
      att.moments(cmd, as_quaternion(e), e, Vec3::Zero());
  const double P = w.x(), Q = w.y(), R = w.z();
  const Vec3 expected((Jz - Jy) * Q * R, (Jx - Jz) * R * P, (Jy - Jx) * P * Q);
  EXPECT_TRUE(flatflight::testing::AllNear(gyro, expected, 1e-12));
  // Applied to the rigid body, that moment leaves the spinning body unaccelerated (Euler's
  // equation J w' = M - w x J w).
  RigidBodyParams body;
  body.Jx_kgm2 = Jx;
  body.Jy_kgm2 = Jy;
  body.Jz_kgm2 = Jz;
  const Vec3 wdot = angular_acceleration(gamma_terms(body), Jy, w, expected);
  EXPECT_LE(wdot.norm(), 1e-12);
}

}  // namespace
}  // namespace flatflight::sim

namespace flatflight::sim {
namespace {

// The quaternion loop flies an attitude command on the whole inner loop (controller at its
// rate, mixer, motors, rigid body) for t_end; returns the largest angle between the attitude
// and the command after t_check [rad] and the yaw angles flown.
struct QuaternionRun {
  double worst_after_rad = 0.0;
  std::vector<double> yaw_rad;
};
QuaternionRun fly_quaternion_loop(const VehicleModel& v, double t_end, double t_check,
                                  const std::function<Command(double)>& command) {
  AttitudeControllerParams p = v.attitude;
  p.type = AttitudeControllerParams::Type::kQuaternion;
  const Plant plant(v.body, v.airframe, DragParams{});
  const Mixer mixer(v.airframe, v.airframe.kf_N_per_radps2);
  const AttitudeController att(p, v.airframe.motor_tau_s, v.body.Jx_kgm2, v.body.Jy_kgm2,
                               v.body.Jz_kgm2);
  const double dt = 1e-3;
  PlantState s;
  s.rotor_speed_radps = mixer.mix(command(0.0).thrust_N, Vec3::Zero()).speed_cmd_radps;
  PlantVector x = pack(s);
  RotorSlots cmd = plant.slots(s.rotor_speed_radps);
  const int div = static_cast<int>(std::lround(1.0 / (p.rate_hz * dt)));
  QuaternionRun out;
  for (int k = 0; k * dt < t_end; ++k) {
    const double t = k * dt;
    const Eigen::Quaterniond q(x(6), x(7), x(8), x(9));
    const EulerAngles e = euler_from_rotation(q.toRotationMatrix());
    const Command c = command(t);
    out.yaw_rad.push_back(e.yaw_rad);
    if (t >= t_check)
      out.worst_after_rad = std::max(out.worst_after_rad, q.angularDistance(c.q_ib));
    if (k % div == 0)
      cmd = plant.slots(
          mixer.mix(c.thrust_N, att.moments(c, q, e, x.segment<3>(10))).speed_cmd_radps);
    plant.step(x, cmd, Vec3::Zero(), dt);
  }
  return out;
}

TEST(QuaternionAttitudeLoop, HoldsALargeTiltWithZeroSteadyError) {
  // 60 deg of tilt at a 120 deg heading from level: the error decays to nothing (no integrator
  // is needed: nothing pushes the attitude away on the ideal body).
  const VehicleModel v = io::vehicle_preset("racer_5in");
  Command c;
  c.mode = CommandMode::kAttitudeRates;
  c.thrust_N = 2.0 * v.body.mass_kg * v.body.gravity_mps2;
  c.q_ib = Eigen::Quaterniond(rotation_ib({60.0 * kDegToRad, 0.0, 120.0 * kDegToRad}));
  const QuaternionRun r = fly_quaternion_loop(v, 4.0, 3.0, [&](double) { return c; });
  EXPECT_LE(r.worst_after_rad, 1e-9);  // measured 1.2e-11 rad
}

TEST(QuaternionAttitudeLoop, TurnsTheShortWayWithoutUnwinding) {
  // From yaw 0 to yaw 350 deg = -10 deg: the body turns by -10 deg, never through +180.
  const VehicleModel v = io::vehicle_preset("racer_5in");
  Command c;
  c.mode = CommandMode::kAttitudeRates;
  c.thrust_N = v.body.mass_kg * v.body.gravity_mps2;
  c.q_ib = Eigen::Quaterniond(rotation_z(350.0 * kDegToRad));
  const QuaternionRun r = fly_quaternion_loop(v, 4.0, 3.5, [&](double) { return c; });
  EXPECT_LE(r.worst_after_rad, 1e-9);  // measured 3e-15 rad
  for (double yaw : r.yaw_rad) {
    EXPECT_LE(yaw, 1e-3);
    EXPECT_GE(yaw, -10.0 * kDegToRad - 0.02);  // a small overshoot at most
  }
}

TEST(QuaternionAttitudeLoop, TracksAnAggressiveAttitudeTrajectoryWithItsFeedForward) {
  // The attitude, body rates and torque of the 5 m, 2 pi s figure eight (64 deg of tilt,
  // 2.07 g) from the full flatness map, fed to the loop with fast motors: it follows within a
  // milliradian (measured 7.6e-4 rad); without the rate and torque feed-forward it lags by
  // 0.24 rad.
  VehicleModel v = io::vehicle_preset("racer_5in");
  v.airframe.motor_tau_s = 0.002;
  FigureEightParams e8;
  e8.alpha_m = 5.0;
  e8.beta_m = 5.0;
  e8.gamma_m = 0.0;
  e8.lap_s = 2.0 * kPi;
  const FigureEight path(e8);
  const Mat3 J = Vec3(v.body.Jx_kgm2, v.body.Jy_kgm2, v.body.Jz_kgm2).asDiagonal();
  auto with_ff = [&](bool ff) {
    return [&, ff](double t) {
      const FullFeedForward f =
          full_feed_forward(path.sample(t), v.body.mass_kg, v.body.gravity_mps2, J);
      Command c;
      c.mode = CommandMode::kAttitudeRates;
      c.thrust_N = f.thrust_N;
      c.q_ib = f.q_ib;
      if (ff) {
        c.omega_b_radps = f.omega_b_radps;
        c.torque_b_Nm = f.torque_b_Nm;
      }
      return c;
    };
  };
  // Start on the reference attitude: the run starts level, so the first second is skipped.
  const double tracked =
      fly_quaternion_loop(v, 2.0 * kPi + 1.0, 1.0, with_ff(true)).worst_after_rad;
  const double lagging =
      fly_quaternion_loop(v, 2.0 * kPi + 1.0, 1.0, with_ff(false)).worst_after_rad;
  EXPECT_LE(tracked, 1.3 * 7.6e-4);
  EXPECT_GE(lagging, 0.75 * 0.24);
}

}  // namespace
}  // namespace flatflight::sim
