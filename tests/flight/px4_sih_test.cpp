// config/px4_sih.yaml: PX4 SIH's quadrotor in SIH's world, whose drag (SIH_KDV = 1 N per m/s,
// isotropic) PX4's users are not told. Flown without it, the vehicle lags behind the reference
// along its velocity; told it (the config's controller.drag_compensation_b_per_s), the error is
// several times smaller; told twice of it, the vehicle runs ahead. Against real PX4 SIH with
// motion capture the same pair measured 0.096 and 0.035 m rms (README, "Against real PX4").

#include <gtest/gtest.h>

#include "flatflight/flight/flight_config.h"
#include "flatflight/flight/flight_setup.h"
#include "support/source_file.h"

namespace flatflight::flight {
namespace {

struct Lag {
  double rms_m = 0.0;
  double along_velocity_m = 0.0;  ///< mean horizontal error along the reference's direction
};

Lag fly_told(const std::string& drag) {
  const std::string text = testing::source_file("config/px4_sih.yaml");
  EXPECT_FALSE(text.empty());
  const io::Config c =
      parse_config(text, {"trajectory.lap_s=7.5", "controller.drag_compensation_b_per_s=" + drag});
  const sim::FlightResult r = fly(c);
  EXPECT_FALSE(r.diverged) << r.message;
  Lag out;
  out.rms_m = r.summary.rms_error_m.norm3d;
  int n = 0;
  for (const LogRow& row : r.log) {
    const Vec3 v = row.x_ref.segment<3>(3);
    if (row.t_s < c.simulation.metrics_start_s || v.head<2>().norm() < 0.3) continue;
    out.along_velocity_m += row.error.head<2>().dot(v.head<2>().normalized());
    ++n;
  }
  out.along_velocity_m /= n;
  return out;
}

TEST(Px4Sih, UntoldDragLagsBehindTheVelocityAndTheConfigTellsIt) {
  const Lag untold = fly_told("[0,0,0]");
  const Lag told = fly_told("[1,1,1]");
  const Lag twice = fly_told("[2,2,2]");
  std::cout << "SIH's drag untold: rms " << untold.rms_m << " m, along the velocity "
            << untold.along_velocity_m << " m; told: " << told.rms_m << " / "
            << told.along_velocity_m << "; told twice: " << twice.rms_m << " / "
            << twice.along_velocity_m << "\n";
  // Measured at lap 7.5 s: untold 0.181 m rms, 0.144 m behind; told 0.0357 m, 4 mm ahead;
  // told twice 0.228 m, 0.153 m ahead.
  EXPECT_LT(untold.along_velocity_m, -0.1);  // behind: the drag holds the vehicle back
  EXPECT_GT(twice.along_velocity_m, 0.1);    // ahead: the feed-forward pushes for drag not there
  EXPECT_LT(std::abs(told.along_velocity_m), 0.2 * std::abs(untold.along_velocity_m));
  EXPECT_LT(told.rms_m, 0.25 * untold.rms_m);
  EXPECT_LT(told.rms_m, 1.3 * 0.0357);
}

}  // namespace
}  // namespace flatflight::flight
