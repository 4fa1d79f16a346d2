#include "flatflight/sim/mixer.h"

#include <random>

#include "flatflight/core/errors.h"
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
