#include "identify_command.h"

#include <fmt/format.h>

#include <cmath>
#include <iostream>

#include "flatflight/core/errors.h"
#include "flatflight/flight/belief.h"
#include "flatflight/identification/aerodynamics_fit.h"
#include "flatflight/io/config.h"
#include "flatflight/io/csv_columns.h"
#include "flatflight/io/px4_topics.h"

namespace flatflight::app {

int run_identify(const IdentifyOptions& o) {
  if (o.config.has_value() == o.mass_kg.has_value())
    throw Error(
        "identify: give the mass the controller believed, by --config (the run's "
        "config.yaml) or --mass-kg, one of them");
  if (o.max_thrust_N && !(o.px4 && o.mass_kg))
    throw Error(
        "identify: --max-thrust-N is for --px4 with --mass-kg (with --config the "
        "vehicle's is taken)");
  if (o.px4 && o.mass_kg && !o.max_thrust_N)
    throw Error(
        "identify: --px4 with --mass-kg needs --max-thrust-N, the vehicle's largest "
        "thrust, to turn PX4's normalised thrust into newtons");
  identification::FitOptions fit;
  double gravity = 9.80665, period_s = 0.01;
  io::Px4ThrustCurve curve;
  if (o.config) {
    const io::Config c = io::load_config({*o.config}, {});
    const flight::Belief belief = flight::simulated_belief(c);
    fit.mass_kg = belief.vehicle.mass_kg;
    gravity = belief.vehicle.gravity_mps2;
    period_s = 1.0 / c.simulation.control_rate_hz;
    curve = {belief.vehicle.max_thrust_N, c.link.thrust.curve_factor};
  } else {
    fit.mass_kg = *o.mass_kg;
    curve.max_thrust_N = o.max_thrust_N.value_or(0.0);
  }
  fit.gravity_mps2 = gravity;
  const auto cols = o.px4 ? io::read_px4_topics(o.log, curve)
                          : io::read_csv_columns(o.log,
                                                 {"t_s", "vn_mps", "ve_mps", "vd_mps", "roll_rad",
                                                  "pitch_rad", "psi_rad", "thrust_cmd_N"},
                                                 {"roll_cmd_rad", "pitch_cmd_rad"});
  identification::LogSamples s;
  const std::size_t n = cols.at("t_s").size();
  s.t_s = cols.at("t_s");
  s.thrust_cmd_N = cols.at("thrust_cmd_N");
  for (std::size_t i = 0; i < n; ++i) {
    s.v_ned_mps.emplace_back(cols.at("vn_mps")[i], cols.at("ve_mps")[i], cols.at("vd_mps")[i]);
    s.attitude.push_back({cols.at("roll_rad")[i], cols.at("pitch_rad")[i], cols.at("psi_rad")[i]});
  }
  if (cols.count("roll_cmd_rad") && cols.count("pitch_cmd_rad")) {
    s.roll_cmd_rad = cols.at("roll_cmd_rad");
    s.pitch_cmd_rad = cols.at("pitch_cmd_rad");
  }
  if (n >= 2) period_s = (s.t_s.back() - s.t_s.front()) / static_cast<double>(n - 1);
  const identification::AerodynamicsFit f = identification::fit_aerodynamics(s, fit);
  std::cout << fmt::format(
      "identify {}: {} rows, believed mass {:.4g} kg\n"
      "  thrust scale        {:.4f}  (the vehicle's thrust acceleration over the believed)\n"
      "  rotor drag D / m    [{:.4f}, {:.4f}, {:.4f}] 1/s (body x, y, z)\n"
      "  quadratic drag k    {:.5f} 1/m\n"
      "  thrust lag          {:.3f} s\n",
      o.log, f.rows, fit.mass_kg, f.thrust_scale, f.rotor_drag_b_per_s.x(),
      f.rotor_drag_b_per_s.y(), f.rotor_drag_b_per_s.z(), f.quadratic_per_m, f.thrust_lag_s);
  if (std::isfinite(f.attitude_lag_s))
    std::cout << fmt::format(
        "  attitude lag        {:.3f} s (roll and pitch behind their commands)\n",
        f.attitude_lag_s);
  std::cout << fmt::format(
      "  residual            {:.3f} m/s^2 rms per axis ({:.3f} before the fit)\nthe keys:\n",
      f.residual_rms_mps2, f.unexplained_rms_mps2);
  for (const std::string& k : identification::fitted_keys(f, fit, period_s))
    std::cout << "  --set " << k << "\n";
  return 0;
}

}  // namespace flatflight::app
