// The fit recovers what a simulated flight was given: 30 s of the racer in scenario fast's
// aerodynamics (linear rotor drag and quadratic airframe drag), 10% heavier than believed,
// 20 ms motors, with motion-capture-sized noise added to the logged velocity and attitude.

#include "flatflight/identification/aerodynamics_fit.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "flatflight/flight/flight_config.h"
#include "flatflight/flight/flight_setup.h"

namespace flatflight::identification {
namespace {

struct Flown {
  LogSamples log;
  io::Config config;
};

// A 30 s flight of a figure eight that speeds up along every body axis (rotating heading,
// vertical extent), with the given aerodynamics.
Flown fly(const std::vector<std::string>& more, std::uint64_t noise_seed) {
  std::vector<std::string> o = {"vehicle.preset=racer_5in",
                                "vehicle.attitude.type=quaternion",
                                "scenario=ideal",
                                "controller.output=attitude_rates",
                                "controller.thrust_lead_s=0.025",
                                "trajectory.type=figure_eight",
                                "trajectory.alpha_m=4",
                                "trajectory.beta_m=4",
                                "trajectory.gamma_m=1.5",
                                "trajectory.lap_s=8",
                                "simulation.duration_s=30",
                                "environment.drag.enabled=true",
                                "environment.drag.rotor_drag_b_Nspm=[0.15, 0.12, 0.05]",
                                "environment.drag.body_cda_m2=0.01",
                                "environment.mismatch.mass_fraction=-0.0909091"};
  o.insert(o.end(), more.begin(), more.end());
  Flown f;
  f.config = flight::parse_config("", o);
  const sim::FlightResult r = flight::fly(f.config);
  std::mt19937_64 rng(noise_seed);
  std::normal_distribution<double> v_noise(0.0, 0.01), angle_noise(0.0, 0.005);
  for (const LogRow& row : r.log) {
    f.log.t_s.push_back(row.t_s);
    f.log.v_ned_mps.push_back(row.x.segment<3>(3) + Vec3(v_noise(rng), v_noise(rng), v_noise(rng)));
    f.log.attitude.push_back({row.attitude.roll_rad + angle_noise(rng),
                              row.attitude.pitch_rad + angle_noise(rng), row.attitude.yaw_rad});
    f.log.thrust_cmd_N.push_back(row.command.thrust_N);
    f.log.roll_cmd_rad.push_back(row.command.roll_rad);
    f.log.pitch_cmd_rad.push_back(row.command.pitch_rad);
  }
  return f;
}

// The mass the controller believed (its thrust's unit); the plant's is c.vehicle.body.mass_kg.
FitOptions options(const io::Config& c) {
  FitOptions o;
  o.mass_kg = c.vehicle.controller_view(c.scenario.mismatch).mass_kg;
  return o;
}

TEST(AerodynamicsFit, RecoversDragThrustScaleAndLagWithinTenPercent) {
  const Flown f = fly({}, 1);
  const AerodynamicsFit fit = fit_aerodynamics(f.log, options(f.config));
  const double m_true = 0.8;  // believed 0.8 / 1.1
  // D / m_true per body axis [1/s], k = rho C_d A / (2 m_true), s = m_believed / m_true. The
  // issue asks 10%; measured: d_x, d_y within 0.8%, s 0.01%, k 2.5%, tau exact on its 2 ms
  // grid. d_z, the least excited (little speed along the thrust axis), came out within 0.2% in
  // the Release build and 8% in the sanitizer build, whose flight differs in the last bits: it
  // is held to the 10%.
  const auto within = [](double fitted, double truth, double fraction) {
    EXPECT_NEAR(fitted, truth, fraction * std::abs(truth)) << fitted << " against " << truth;
  };
  within(fit.rotor_drag_b_per_s.x(), 0.15 / m_true, 0.03);
  within(fit.rotor_drag_b_per_s.y(), 0.12 / m_true, 0.03);
  within(fit.rotor_drag_b_per_s.z(), 0.05 / m_true, 0.10);
  within(fit.quadratic_per_m, 1.225 * 0.01 / (2.0 * m_true), 0.06);
  within(fit.thrust_scale, 1.0 / 1.1, 0.01);
  EXPECT_NEAR(fit.thrust_lag_s, 0.02, 0.0021);
  // The fit explains most of what the plain model (s = 1, no drag) does not.
  EXPECT_LE(fit.residual_rms_mps2, 0.3 * fit.unexplained_rms_mps2);  // 0.21 of 0.97 m/s^2
  const std::vector<std::string> keys = fitted_keys(fit, options(f.config), 0.01);
  EXPECT_NE(keys[0].find("vehicle.mass_kg=0.8"), std::string::npos) << keys[0];
}

TEST(AerodynamicsFit, ADifferentVehicleGivesItsOwnNumbers) {
  // Twice the drag, a lighter vehicle than believed, 40 ms motors: the fit follows.
  const Flown f = fly({"environment.drag.rotor_drag_b_Nspm=[0.3, 0.24, 0.1]",
                       "environment.mismatch.mass_fraction=0.1", "vehicle.motor_tau_s=0.04"},
                      2);
  const AerodynamicsFit fit = fit_aerodynamics(f.log, options(f.config));
  const double m_true = 0.8;  // believed 0.8 * 1.1
  EXPECT_NEAR(fit.rotor_drag_b_per_s.x(), 0.3 / m_true, 0.03 * 0.3 / m_true);
  EXPECT_NEAR(fit.rotor_drag_b_per_s.y(), 0.24 / m_true, 0.03 * 0.24 / m_true);
  EXPECT_NEAR(fit.thrust_scale, 1.1, 0.01 * 1.1);
  EXPECT_NEAR(fit.thrust_lag_s, 0.04, 0.0021);
}

TEST(AerodynamicsFit, TheAttitudeDelayIsFoundOverRollAndPitchTogether) {
  // The flown roll and pitch replaced by their commands 64 ms late (each channel interpolated
  // within itself): the delay fit finds 64 ms on its 2 ms grid.
  Flown f = fly({}, 5);
  const std::vector<double>& t = f.log.t_s;
  const auto late = [&t](const std::vector<double>& x, double s) {
    const auto it = std::upper_bound(t.begin(), t.end(), s);
    const std::size_t j =
        std::clamp<std::size_t>(static_cast<std::size_t>(it - t.begin()), 1, t.size() - 1);
    return x[j - 1] + (s - t[j - 1]) / (t[j] - t[j - 1]) * (x[j] - x[j - 1]);
  };
  for (std::size_t i = 0; i < t.size(); ++i) {
    f.log.attitude[i].roll_rad = late(f.log.roll_cmd_rad, t[i] - 0.064);
    f.log.attitude[i].pitch_rad = late(f.log.pitch_cmd_rad, t[i] - 0.064);
  }
  EXPECT_NEAR(fit_aerodynamics(f.log, options(f.config)).attitude_lag_s, 0.064, 0.0011);
}

TEST(AerodynamicsFit, BadLogsAreRefusedByName) {
  LogSamples empty;
  FitOptions o;
  o.mass_kg = 1.0;
  EXPECT_THROW(fit_aerodynamics(empty, o), IdentificationError);
  Flown f = fly({"simulation.duration_s=3"}, 3);
  FitOptions bad = options(f.config);
  bad.mass_kg = -1.0;
  try {
    fit_aerodynamics(f.log, bad);
    ADD_FAILURE();
  } catch (const IdentificationError& e) {
    EXPECT_NE(std::string(e.what()).find("mass_kg"), std::string::npos) << e.what();
  }
  f.log.v_ned_mps[7].x() = std::nan("");
  try {
    fit_aerodynamics(f.log, options(f.config));
    ADD_FAILURE();
  } catch (const IdentificationError& e) {
    EXPECT_NE(std::string(e.what()).find("row 8"), std::string::npos) << e.what();
  }
  // A hover excites no drag: refused, not a made-up coefficient.
  Flown hover = fly({"trajectory.type=hover", "simulation.duration_s=5"}, 4);
  try {
    fit_aerodynamics(hover.log, options(hover.config));
    ADD_FAILURE();
  } catch (const IdentificationError& e) {
    EXPECT_NE(std::string(e.what()).find("does not excite"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace flatflight::identification
