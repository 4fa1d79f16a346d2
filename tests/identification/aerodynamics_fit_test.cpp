// The fit recovers what a simulated flight was given: 30 s of the racer in scenario fast's
// aerodynamics (linear rotor drag and quadratic airframe drag), 10% heavier than believed,
// 20 ms motors, with motion-capture-sized noise added to the logged velocity and attitude.

#include "flatflight/identification/aerodynamics_fit.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "flatflight/core/errors.h"
#include "flatflight/core/rotation.h"
#include "flatflight/flight/flight_config.h"
#include "flatflight/flight/flight_setup.h"
#include "flatflight/io/px4_topics.h"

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

// A PX4 log's topics as ulog2csv exports them (io/px4_topics.h), written from the same flight:
// microsecond stamps from boot, the attitude at its own times (3 ms after the local position's),
// the thrust setpoint normalised by the largest thrust. Read back onto the local position's
// times, the fit gives what the log.csv columns give.
void write_px4_topics(const Flown& f, const std::string& prefix, double max_thrust_N) {
  const auto file = [&](const std::string& topic) {
    return std::ofstream(prefix + "_" + topic + "_0.csv");
  };
  std::ofstream pos = file("vehicle_local_position"), att = file("vehicle_attitude"),
                thr = file("vehicle_thrust_setpoint"), sp = file("vehicle_attitude_setpoint");
  pos << "timestamp,timestamp_sample,x,y,z,vx,vy,vz\n";
  att << "timestamp,q[0],q[1],q[2],q[3]\n";
  thr << "timestamp,xyz[0],xyz[1],xyz[2]\n";
  sp << "timestamp,q_d[0],q_d[1],q_d[2],q_d[3]\n";
  pos.precision(10);
  att.precision(10);
  thr.precision(10);
  sp.precision(10);
  const LogSamples& l = f.log;
  for (std::size_t i = 0; i < l.t_s.size(); ++i) {
    const long us = std::lround(l.t_s[i] * 1e6) + 5'000'000;  // 5 s after boot
    const Vec3& v = l.v_ned_mps[i];
    pos << us << "," << us << ",0,0,0," << v.x() << "," << v.y() << "," << v.z() << "\n";
    const Eigen::Quaterniond q(rotation_ib(l.attitude[i]));
    att << us + 3000 << "," << q.w() << "," << q.x() << "," << q.y() << "," << q.z() << "\n";
    thr << us << ",0,0," << -l.thrust_cmd_N[i] / max_thrust_N << "\n";
    const Eigen::Quaterniond qd(
        rotation_ib({l.roll_cmd_rad[i], l.pitch_cmd_rad[i], l.attitude[i].yaw_rad}));
    sp << us << "," << qd.w() << "," << qd.x() << "," << qd.y() << "," << qd.z() << "\n";
  }
}

TEST(Px4Topics, AUlog2csvExportFitsAsTheLogDoes) {
  const Flown f = fly({}, 1);
  const std::string dir = ::testing::TempDir() + "/px4_topics";
  std::filesystem::create_directories(dir);
  const double max_thrust = 40.0;
  write_px4_topics(f, dir + "/log_7", max_thrust);
  const auto cols = io::read_px4_topics(dir + "/log_7", {max_thrust, 0.0});
  LogSamples px4;
  px4.t_s = cols.at("t_s");
  px4.thrust_cmd_N = cols.at("thrust_cmd_N");
  px4.roll_cmd_rad = cols.at("roll_cmd_rad");
  px4.pitch_cmd_rad = cols.at("pitch_cmd_rad");
  for (std::size_t i = 0; i < px4.t_s.size(); ++i) {
    px4.v_ned_mps.emplace_back(cols.at("vn_mps")[i], cols.at("ve_mps")[i], cols.at("vd_mps")[i]);
    px4.attitude.push_back(
        {cols.at("roll_rad")[i], cols.at("pitch_rad")[i], cols.at("psi_rad")[i]});
  }
  // From the local position's first sample, which is before the attitude's first: skipped.
  EXPECT_EQ(px4.t_s.size(), f.log.t_s.size() - 1);
  EXPECT_NEAR(px4.t_s.front(), 0.01, 1e-9);
  const AerodynamicsFit direct = fit_aerodynamics(f.log, options(f.config));
  const AerodynamicsFit from_px4 = fit_aerodynamics(px4, options(f.config));
  EXPECT_NEAR(from_px4.rotor_drag_b_per_s.x(), direct.rotor_drag_b_per_s.x(),
              0.03 * direct.rotor_drag_b_per_s.x());
  EXPECT_NEAR(from_px4.rotor_drag_b_per_s.y(), direct.rotor_drag_b_per_s.y(),
              0.03 * direct.rotor_drag_b_per_s.y());
  EXPECT_NEAR(from_px4.thrust_scale, direct.thrust_scale, 0.005 * direct.thrust_scale);
  EXPECT_NEAR(from_px4.thrust_lag_s, direct.thrust_lag_s, 0.0021);
  EXPECT_NEAR(from_px4.attitude_lag_s, direct.attitude_lag_s, 0.0051);
  // A curve factor maps the same throttle to other newtons: the scale follows.
  const auto curved = io::read_px4_topics(dir + "/log_7", {max_thrust, 0.5});
  EXPECT_LT(curved.at("thrust_cmd_N")[100], px4.thrust_cmd_N[100]);
  // A missing topic names its file; a time going back names the row.
  try {
    io::read_px4_topics(dir + "/other", {max_thrust, 0.0});
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("other_vehicle_local_position_0.csv"), std::string::npos)
        << e.what();
  }
  {
    std::ofstream back(dir + "/log_7_vehicle_thrust_setpoint_0.csv", std::ios::app);
    back << "1000,0,0,-0.5\n";
  }
  try {
    io::read_px4_topics(dir + "/log_7", {max_thrust, 0.0});
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("timestamp goes back"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace flatflight::identification
