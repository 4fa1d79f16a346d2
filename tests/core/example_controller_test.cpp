// The template controller (pd_ff, example_controller.h) by physics: it tracks, it is built
// from its registry row, and without an integrator a vehicle heavier than believed hovers
// below the reference by g (m_true / m_believed - 1) / kp, which the PID's integrator removes.

#include "flatflight/core/example_controller.h"

#include <gtest/gtest.h>

#include "flatflight/core/controller_registry.h"
#include "flatflight/flight/flight_config.h"
#include "flatflight/flight/flight_setup.h"
#include "flatflight/io/config.h"

namespace flatflight {
namespace {

io::Config hover(const std::string& type) {
  return flight::parse_config(
      "", {"scenario=ideal", "trajectory.type=hover", "environment.mismatch.mass_fraction=-0.1",
           "controller.type=" + type, "simulation.duration_s=20"});
}

TEST(ExampleController, IsBuiltFromItsRegistryRowAndNotCompared) {
  const ControllerKind& k = controller_kind(ControllerType::kPdFF);
  EXPECT_STREQ(k.name, "pd_ff");
  EXPECT_FALSE(k.compared);
  EXPECT_FALSE(k.attitude_modes);
  const io::Config c = hover("pd_ff");
  const auto t = io::make_trajectory(c.trajectory);
  const auto controller = flight::make_controller(c, *t);
  EXPECT_NE(dynamic_cast<ExamplePdController*>(controller.get()), nullptr);
}

TEST(ExampleController, AHeavierVehicleSagsByTheStaticErrorOfAPdLaw) {
  const io::Config c = hover("pd_ff");
  const sim::FlightResult r = flight::fly(c);
  ASSERT_FALSE(r.diverged) << r.message;
  // The controller believes m_b = 0.9 m_t: T = m_b (g + kp e) = m_t g.
  const double kp = c.controller.pid.kp.z();
  const double sag_m = c.vehicle.body.gravity_mps2 * (1.0 / 0.9 - 1.0) / kp;
  const double down_error_m = r.log.back().error(2);
  EXPECT_GT(down_error_m, 0.0);  // NED: below the reference
  EXPECT_NEAR(down_error_m, sag_m, 0.03 * sag_m);
  // The same hover with the PID's integrator: no static error.
  const sim::FlightResult pid = flight::fly(hover("pid"));
  EXPECT_LT(std::abs(pid.log.back().error(2)), 0.02 * sag_m);
}

TEST(ExampleController, TracksTheFigureEightWithItsFeedForward) {
  const sim::FlightResult r =
      flight::fly(flight::parse_config("", {"scenario=ideal", "controller.type=pd_ff"}));
  ASSERT_FALSE(r.diverged);
  EXPECT_LT(r.summary.rms_error_m.norm3d, 0.003);  // measured 0.0022 m
  const sim::FlightResult no_ff =
      flight::fly(flight::parse_config("", {"scenario=ideal", "controller.type=pid"}));
  EXPECT_GT(no_ff.summary.rms_error_m.norm3d, 5 * r.summary.rms_error_m.norm3d);
}

}  // namespace
}  // namespace flatflight
