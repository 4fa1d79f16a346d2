#include "flatflight/sim/mixer.h"

#include <random>

#include "flatflight/core/errors.h"
#include "flatflight/sim/plant.h"
#include "support/matchers.h"

namespace flatflight::sim {
namespace {
using flatflight::testing::AllNear;

AirframeParams airframe(const std::string& preset) {
  AirframeParams a;
  a.rotors = rotor_layout(preset, 0.3);
  return a;
}

TEST(Mixer, AllocationRoundTripIsExactWhenUnsaturated) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> m(-0.3, 0.3), yaw(-0.05, 0.05);
  for (const char* preset : {"quad_plus", "quad_x", "hexa_plus", "hexa_x", "octo_plus", "octo_x"}) {
    const AirframeParams a = airframe(preset);
    const Mixer mixer(a, a.kf_N_per_radps2);
    const double hover = 0.5 * a.max_thrust_N();
    for (int i = 0; i < 200; ++i) {
      const Vec3 M(m(rng), m(rng), yaw(rng));
      const MixerOutput out = mixer.mix(hover, M);
      ASSERT_FALSE(out.saturated) << preset;
      const Eigen::Vector4d wrench = rotor_wrench(a, out.speed_cmd_radps);
      EXPECT_TRUE(AllNear(wrench, Eigen::Vector4d(hover, M.x(), M.y(), M.z()), 1e-9)) << preset;
    }
  }
}

TEST(Mixer, SaturationKeepsThrustAndTiltBeforeYaw) {
  const AirframeParams a = airframe("hexa_x");
  const Mixer mixer(a, a.kf_N_per_radps2);
  const double hover = 0.5 * a.max_thrust_N();
  const Vec3 M(0.5, -0.4, 5.0);  // far more yaw than the rotors can give
  const MixerOutput out = mixer.mix(hover, M);
  EXPECT_TRUE(out.saturated);
  EXPECT_EQ(out.rp_scale, 1.0);
  EXPECT_LT(out.yaw_scale, 1.0);
  const Eigen::Vector4d w = rotor_wrench(a, out.speed_cmd_radps);
  EXPECT_NEAR(w(0), hover, 1e-9);
  EXPECT_NEAR(w(1), M.x(), 1e-9);
  EXPECT_NEAR(w(2), M.y(), 1e-9);
  EXPECT_NEAR(w(3), out.yaw_scale * M.z(), 1e-9);
  EXPECT_LE(out.speed_cmd_radps.maxCoeff(), a.max_speed_radps + 1e-9);
  EXPECT_GE(out.speed_cmd_radps.minCoeff(), a.min_speed_radps - 1e-9);
}

TEST(Mixer, ThrustBeyondTheRotorsIsClamped) {
  const AirframeParams a = airframe("quad_x");
  const Mixer mixer(a, a.kf_N_per_radps2);
  const MixerOutput out = mixer.mix(2 * a.max_thrust_N(), Vec3(0.1, 0, 0));
  EXPECT_TRUE(out.saturated);
  EXPECT_NEAR(rotor_wrench(a, out.speed_cmd_radps)(0), a.max_thrust_N(), 1e-9);
  // Without a moment too, and below idle: the collective is clamped and the saturation said.
  for (double thrust : {2 * a.max_thrust_N(), 0.5 * a.min_thrust_N()}) {
    const MixerOutput pure = mixer.mix(thrust, Vec3::Zero());
    EXPECT_TRUE(pure.saturated) << thrust;
    EXPECT_NEAR(rotor_wrench(a, pure.speed_cmd_radps)(0),
                std::clamp(thrust, a.min_thrust_N(), a.max_thrust_N()), 1e-9);
  }
}

TEST(Mixer, AirmodeKeepsTheRollMomentNearIdleWhereThrustFirstLosesIt) {
  // At idle thrust every rotor sits at its minimum: a roll moment needs some rotors lower,
  // which thrust-first cannot give (its roll vanishes) and airmode buys with extra thrust.
  AirframeParams a = airframe("quad_x");
  const double idle = a.min_thrust_N();
  const Vec3 M(0.4, 0.0, 0.0);
  const MixerOutput first = Mixer(a, a.kf_N_per_radps2).mix(idle, M);
  EXPECT_TRUE(first.saturated);
  EXPECT_NEAR(rotor_wrench(a, first.speed_cmd_radps)(1), 0.0, 1e-9);
  EXPECT_NEAR(rotor_wrench(a, first.speed_cmd_radps)(0), idle, 1e-9);
  a.mixer = AirframeParams::MixerPriority::kAirmode;
  const MixerOutput air = Mixer(a, a.kf_N_per_radps2).mix(idle, M);
  EXPECT_TRUE(air.saturated);  // the thrust is not what was asked
  EXPECT_EQ(air.rp_scale, 1.0);
  const Eigen::Vector4d w = rotor_wrench(a, air.speed_cmd_radps);
  EXPECT_NEAR(w(1), M.x(), 1e-9);
  EXPECT_NEAR(w(2), 0.0, 1e-9);
  EXPECT_GT(w(0), idle);
  EXPECT_GE(air.speed_cmd_radps.minCoeff(), a.min_speed_radps - 1e-9);
  // Unsaturated requests are allocated exactly as before.
  const MixerOutput mid = Mixer(a, a.kf_N_per_radps2).mix(0.5 * a.max_thrust_N(), M);
  EXPECT_FALSE(mid.saturated);
  EXPECT_TRUE(AllNear(rotor_wrench(a, mid.speed_cmd_radps),
                      Eigen::Vector4d(0.5 * a.max_thrust_N(), M.x(), 0.0, 0.0), 1e-9));
}

TEST(Mixer, AirmodeKeepsTheRollMomentNearFullThrustByGivingUpThrust) {
  // At full thrust every rotor is at its maximum: a roll moment needs some rotors faster, so
  // airmode lowers the collective (the moment kept whole, the thrust below what was asked) and
  // no rotor is asked beyond its maximum.
  AirframeParams a = airframe("quad_x");
  a.mixer = AirframeParams::MixerPriority::kAirmode;
  const Vec3 M(-0.4, 0.2, 0.0);
  const MixerOutput out = Mixer(a, a.kf_N_per_radps2).mix(a.max_thrust_N(), M);
  EXPECT_TRUE(out.saturated);
  EXPECT_EQ(out.rp_scale, 1.0);
  const Eigen::Vector4d w = rotor_wrench(a, out.speed_cmd_radps);
  EXPECT_NEAR(w(1), M.x(), 1e-9);
  EXPECT_NEAR(w(2), M.y(), 1e-9);
  EXPECT_LT(w(0), a.max_thrust_N() - 0.1);
  EXPECT_LE(out.speed_cmd_radps.maxCoeff(), a.max_speed_radps + 1e-9);
  EXPECT_NEAR(out.speed_cmd_radps.maxCoeff(), a.max_speed_radps, 1e-9);  // no more given up
}

TEST(Airframe, PresetsAreBalanced) {
  for (const char* preset : {"quad_plus", "quad_x", "hexa_plus", "hexa_x", "octo_plus", "octo_x"}) {
    const AirframeParams a = airframe(preset);
    EXPECT_TRUE(a.validate().empty()) << preset;
    Vec3 sum = Vec3::Zero();
    int spin = 0;
    for (const auto& r : a.rotors) {
      sum += r.position_b_m;
      spin += r.spin;
      EXPECT_NEAR(r.position_b_m.norm(), 0.3, 1e-12);
    }
    EXPECT_TRUE(AllNear(sum, Vec3::Zero(), 1e-12)) << preset;
    EXPECT_EQ(spin, 0) << preset;
  }
  EXPECT_TRUE(flatflight::testing::ThrowsWithMessage<ConfigError>([] { rotor_layout("tri", 0.3); },
                                                                  "hexa_x"));
}

}  // namespace
}  // namespace flatflight::sim

namespace flatflight::sim {
namespace {

// A rotor spinning clockwise seen from above has its angular velocity along +z_b (FRD: down).
// Spinning it up pushes the body the other way: a reaction torque along -z_b, so the nose
// turns left (counter-clockwise seen from above, yaw rate r decreasing). Checked in the mixer,
// the wrench and the plant independently, each against that rule and not against each other.
struct SpinGroups {
  AirframeParams a;
  RotorVector w;
};

SpinGroups clockwise_rotors_faster() {
  SpinGroups g;
  g.a.rotors = rotor_layout("hexa_x", 0.3);
  g.w.resize(6);
  for (int i = 0; i < 6; ++i) g.w(i) = g.a.rotors[static_cast<size_t>(i)].spin == 1 ? 600.0 : 400.0;
  return g;
}

TEST(RotorPhysics, ClockwiseRotorsSpunUpYawTheBodyCounterClockwise) {
  const SpinGroups g = clockwise_rotors_faster();
  const double km = g.a.km_Nm_per_radps2;
  const double expected_Nm = -3.0 * km * (600.0 * 600.0 - 400.0 * 400.0);  // along +z_b
  const Eigen::Vector4d wrench = rotor_wrench(g.a, g.w);
  EXPECT_NEAR(wrench(3), expected_Nm, 1e-12);
  EXPECT_NEAR(wrench(1), 0.0, 1e-12);  // the hexagon keeps roll and pitch balanced
  EXPECT_NEAR(wrench(2), 0.0, 1e-12);

  // The plant: level, at rest, these rotor speeds held: r' = M_z / Jz < 0.
  const RigidBodyParams body;
  const Plant plant(body, g.a, DragParams{});
  PlantState s;
  s.rotor_speed_radps = g.w;
  const PlantVector x = pack(s);
  const PlantVector xd = plant.derivative(x, plant.slots(g.w), Vec3::Zero());
  EXPECT_NEAR(xd(12), expected_Nm / body.Jz_kgm2, 1e-9);
  EXPECT_LT(xd(12), 0.0);
}

TEST(RotorPhysics, MixerSpinsUpTheCounterClockwiseRotorsForAPositiveYawMoment) {
  // A positive yaw moment (nose right, clockwise seen from above) is the reaction of rotors
  // turning counter-clockwise: those (spin -1) must run faster.
  AirframeParams a;
  a.rotors = rotor_layout("quad_x", 0.3);
  const Mixer mixer(a, a.kf_N_per_radps2);
  const MixerOutput out = mixer.mix(0.5 * a.max_thrust_N(), Vec3(0.0, 0.0, 0.2));
  ASSERT_FALSE(out.saturated);
  for (int i = 0; i < 4; ++i) {
    const double w = out.speed_cmd_radps(i);
    const double other = out.speed_cmd_radps((i + 1) % 4);
    if (a.rotors[static_cast<size_t>(i)].spin == -1)
      EXPECT_GT(w, other + 1.0) << i;
    else
      EXPECT_LT(w, other - 1.0) << i;
  }
}

TEST(RotorPhysics, RollAndPitchMomentsComeFromTheRotorsOnTheOtherSide) {
  // FRD: a positive roll moment (right side down) needs more thrust on the left (y < 0); a
  // positive pitch moment (nose up) more thrust at the front (x > 0).
  AirframeParams a;
  a.rotors = rotor_layout("quad_plus", 0.3);  // rotors at +x, +y, -x, -y
  RotorVector w(4);
  w << 500, 500, 500, 600;  // the left rotor (-y) faster
  EXPECT_GT(rotor_wrench(a, w)(1), 0.0);
  w << 600, 500, 500, 500;  // the front rotor (+x) faster
  EXPECT_GT(rotor_wrench(a, w)(2), 0.0);
}

}  // namespace
}  // namespace flatflight::sim
