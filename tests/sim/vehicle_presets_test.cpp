#include "flatflight/io/vehicle_presets.h"

#include <gtest/gtest.h>

#include "flatflight/core/errors.h"
#include "flatflight/flight/flight_config.h"
#include "flatflight/flight/flight_setup.h"
#include "flatflight/io/config.h"
#include "flatflight/sim/vehicle_presets.h"
#include "support/matchers.h"

namespace flatflight::sim {
namespace {

TEST(VehiclePresets, EachIsAPhysicalVehicleWithItsStatedNumbers) {
  for (const char* name : {"hexa_paper", "racer_5in", "crazyflie", "hummingbird"}) {
    const VehicleModel v = io::vehicle_preset(name);
    EXPECT_EQ(v.validate(), "") << name;
    EXPECT_EQ(v.preset, name);
  }
  // Thrust-to-weight from the rotor constants, by hand: N kf w_max^2 / (m g).
  const double g = 9.80665;
  EXPECT_NEAR(derived_quantities(io::vehicle_preset("racer_5in")).thrust_to_weight,
              4 * (9.8 / 9e6) * 9e6 / (0.8 * g), 1e-12);
  EXPECT_GE(derived_quantities(io::vehicle_preset("racer_5in")).thrust_to_weight, 4.99);
  EXPECT_NEAR(derived_quantities(io::vehicle_preset("hummingbird")).thrust_to_weight,
              4 * 5.57e-6 * 1500.0 * 1500.0 / (0.5 * g), 1e-12);
  EXPECT_NEAR(derived_quantities(io::vehicle_preset("crazyflie")).thrust_to_weight,
              4 * 2.3e-8 * 2500.0 * 2500.0 / (0.03 * g), 1e-12);
  // Hover: each of the N rotors carries m g / N at kf w^2.
  const VehicleDerived d = derived_quantities(io::vehicle_preset("hexa_paper"));
  EXPECT_NEAR(6 * 8.642e-6 * d.hover_speed_radps * d.hover_speed_radps, 1.5 * g, 1e-9);
  const VehicleModel h = io::vehicle_preset("hummingbird");
  EXPECT_EQ(h.body.Jx_kgm2, 3.65e-3);
  EXPECT_EQ(h.body.Jz_kgm2, 7.03e-3);
  EXPECT_EQ(h.airframe.motor_tau_s, 0.005);
  EXPECT_NEAR(h.airframe.rotors[0].position_b_m.head<2>().norm(), 0.17, 1e-12);
  EXPECT_TRUE(testing::ThrowsWithMessage<ConfigError>(
      [] { io::vehicle_preset("x500"); },
      "vehicle.preset = 'x500' is not allowed: use one of hexa_paper, racer_5in, crazyflie, "
      "hummingbird"));
}

TEST(VehiclePresets, ThePointMassInertiaIsTheStatedModel) {
  // hexa_paper's shape: 0.1 kg at each of 6 hubs 0.3 m out, 0.9 kg in a sphere of radius
  // 0.15 m: Jz = 6 (0.1)(0.09) + 0.4 (0.9)(0.15)^2 = 0.0621; Jx = Jy = 0.1 (0.09)(3) + 0.0081.
  RigidBodyParams b;
  b.mass_kg = 1.5;
  set_point_mass_inertia(b, rotor_layout("hexa_x", 0.3));
  EXPECT_NEAR(b.Jz_kgm2, 0.0621, 1e-12);
  EXPECT_NEAR(b.Jx_kgm2, 0.0351, 1e-12);
  EXPECT_NEAR(b.Jy_kgm2, 0.0351, 1e-12);
  // Within 20% of the measured Hummingbird.
  b.mass_kg = 0.5;
  set_point_mass_inertia(b, rotor_layout("quad_x", 0.17));
  EXPECT_NEAR(b.Jx_kgm2 / 3.65e-3, 1.0, 0.2);
  EXPECT_NEAR(b.Jz_kgm2 / 7.03e-3, 1.0, 0.2);
}

TEST(VehiclePresets, AChangedMassWithoutInertiaTakesTheModelNotTheOldInertia) {
  const io::Config heavy = flight::parse_config("", {"vehicle.mass_kg=3.0"});
  EXPECT_NEAR(heavy.vehicle.body.Jz_kgm2, 2 * 0.0621, 1e-12);  // linear in the mass
  const io::Config given =
      flight::parse_config("", {"vehicle.mass_kg=3.0", "vehicle.Jz_kgm2=0.05"});
  EXPECT_EQ(given.vehicle.body.Jz_kgm2, 0.05);
  EXPECT_EQ(given.vehicle.body.Jx_kgm2, 0.030);  // the preset's, since one moment was given
  const io::Config plain = flight::parse_config("", {"vehicle.preset=hummingbird"});
  EXPECT_EQ(plain.vehicle.body.Jy_kgm2, 3.68e-3);
  // The dump replays the preset exactly.
  const io::Config racer = flight::parse_config("", {"vehicle.preset=racer_5in"});
  EXPECT_EQ(io::dump_config(flight::parse_config(io::dump_config(racer), {})),
            io::dump_config(racer));
}

TEST(VehiclePresets, EachFliesThePapersFigureEightInScenarioIdeal) {
  // The paper's vehicle class, a racer, a Crazyflie and a Hummingbird. Through the paper's
  // interface each keeps its attitude loop's lag (measured 4.5-11.5 mm rms); with the
  // fast-flight stack (quaternion loop, attitude_rates, thrust and torque taken ahead by the
  // motor time constant plus half the command period) 0.017-0.052 mm.
  for (const char* name : {"hexa_paper", "racer_5in", "crazyflie", "hummingbird"}) {
    const std::string preset = std::string("vehicle.preset=") + name;
    const auto r = flight::fly(flight::parse_config("", {preset, "scenario=ideal"}));
    ASSERT_FALSE(r.diverged) << name << ": " << r.message;
    EXPECT_LE(r.summary.rms_error_m.norm3d, 1.3 * 0.0115) << name;
    const double tau = flight::parse_config("", {preset}).vehicle.airframe.motor_tau_s;
    const auto f = flight::fly(
        flight::parse_config("", {preset, "scenario=ideal", "vehicle.attitude.type=quaternion",
                                  "controller.output=attitude_rates",
                                  "controller.thrust_lead_s=" + std::to_string(tau + 0.005)}));
    ASSERT_FALSE(f.diverged) << name << ": " << f.message;
    EXPECT_LE(f.summary.rms_error_m.norm3d, 1.3 * 0.000052) << name;
  }
}

}  // namespace
}  // namespace flatflight::sim
