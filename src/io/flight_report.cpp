#include "flatflight/io/flight_report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "flatflight/core/errors.h"
#include "flatflight/core/flatness_map.h"
#include "flatflight/core/full_flatness_map.h"
#include "flatflight/core/rotation.h"

namespace flatflight::io {

const char* const kReferenceColumns =
    "t_s,pn_m,pe_m,pd_m,vn_mps,ve_mps,vd_mps,psi_rad,thrust_N,roll_rad,pitch_rad,yaw_rate_radps";

std::string reference_csv(const Trajectory& trajectory, const VehicleParams& v, double rate_hz,
                          double duration_s) {
  std::string out = kReferenceColumns;
  out += '\n';
  const long n = std::lround(duration_s * rate_hz);
  for (long i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / rate_hz;
    const FlatOutput y = trajectory.sample(t);
    const FeedForward ff = feed_forward(y, v.mass_kg, v.gravity_mps2);
    if (ff.status != MapStatus::kOk)
      throw InfeasibleTrajectoryError(
          fmt::format("trajectory singular at t = {} s: {}", t, to_string(ff.status)));
    // 17 significant digits: the CSV reproduces the library's doubles exactly.
    out += fmt::format(
        "{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:."
        "17g}\n",
        t, y.p_ned_m.x(), y.p_ned_m.y(), y.p_ned_m.z(), y.v_ned_mps.x(), y.v_ned_mps.y(),
        y.v_ned_mps.z(), wrap_angle(y.psi_rad), ff.command.thrust_N, ff.command.roll_rad,
        ff.command.pitch_rad, ff.command.yaw_rate_radps);
  }
  return out;
}

std::string pieces_csv(const MinSnapTrajectory& trajectory) {
  std::string out = "segment,axis,t0_s,duration_s,c0_m,c1_m,c2_m,c3_m,c4_m,c5_m,c6_m,c7_m\n";
  const auto& knots = trajectory.knot_times_s();
  const auto& C = trajectory.coefficients();
  const char* axes[] = {"n", "e", "d"};
  for (std::size_t s = 0; s < C.size(); ++s)
    for (int a = 0; a < 3; ++a) {
      out += fmt::format("{},{},{:.17g},{:.17g}", s, axes[a], knots[s], knots[s + 1] - knots[s]);
      for (int j = 0; j < 8; ++j) out += fmt::format(",{:.17g}", C[s](j, a));
      out += '\n';
    }
  return out;
}

std::string profile_csv(const Trajectory& trajectory, double rate_hz) {
  std::string out =
      "t_s,pn_m,pe_m,pd_m,vn_mps,ve_mps,vd_mps,an_mps2,ae_mps2,ad_mps2,jn_mps3,je_mps3,jd_mps3,"
      "sn_mps4,se_mps4,sd_mps4,psi_rad,psi_rate_radps,psi_accel_radps2\n";
  const long n = std::lround(trajectory.period_s() * rate_hz);
  for (long i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / rate_hz;
    const FlatOutput y = trajectory.sample(t);
    out += fmt::format("{}", t);
    for (const Vec3* v : {&y.p_ned_m, &y.v_ned_mps, &y.a_ned_mps2, &y.j_ned_mps3, &y.s_ned_mps4})
      out += fmt::format(",{:.17g},{:.17g},{:.17g}", v->x(), v->y(), v->z());
    out +=
        fmt::format(",{:.17g},{:.17g},{:.17g}\n", y.psi_rad, y.psi_rate_radps, y.psi_accel_radps2);
  }
  return out;
}

std::string plan_samples_csv(const Trajectory& trajectory, const VehicleParams& v, double rate_hz) {
  std::string out = "t_s,pn_m,pe_m,pd_m,speed_mps,tilt_deg,thrust_N,p_radps,q_radps,r_radps";
  const Eigen::Index rotors = v.rotors.thrust_from_wrench.rows();
  for (Eigen::Index i = 0; i < rotors; ++i) out += fmt::format(",rotor{}_radps", i + 1);
  out += '\n';
  const long n = std::lround(trajectory.period_s() * rate_hz);
  for (long i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / rate_hz;
    const FlatOutput y = trajectory.sample(t);
    const FullFeedForward f = full_feed_forward(y, v.mass_kg, v.gravity_mps2, v.inertia_b_kgm2);
    if (f.status != MapStatus::kOk) continue;
    const Vec3 z = f.R_ib.col(2);  // body down in NED: the tilt is its angle from down
    out += fmt::format("{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}", t,
                       y.p_ned_m.x(), y.p_ned_m.y(), y.p_ned_m.z(), y.v_ned_mps.norm(),
                       std::acos(std::clamp(z.z(), -1.0, 1.0)) / kDegToRad, f.thrust_N,
                       f.omega_b_radps.x(), f.omega_b_radps.y(), f.omega_b_radps.z());
    if (rotors > 0) {
      const RotorVector thrusts = v.rotors.thrusts_N(f.thrust_N, f.torque_b_Nm);
      for (Eigen::Index k = 0; k < rotors; ++k)
        out += fmt::format(",{:.9g}", v.rotors.speed_radps(thrusts(k)));
    }
    out += '\n';
  }
  return out;
}

std::string flight_log_csv(const std::vector<LogRow>& log) {
  std::string out =
      "t_s,pn_ref_m,pe_ref_m,pd_ref_m,vn_ref_mps,ve_ref_mps,vd_ref_mps,psi_ref_rad,"
      "pn_m,pe_m,pd_m,vn_mps,ve_mps,vd_mps,psi_rad,roll_rad,pitch_rad,p_radps,q_radps,r_radps,"
      "thrust_cmd_N,roll_cmd_rad,pitch_cmd_rad,yaw_rate_cmd_radps";
  const Eigen::Index rotors = log.empty() ? 0 : log.front().rotor_speed_radps.size();
  for (Eigen::Index i = 0; i < rotors; ++i) out += fmt::format(",rotor{}_radps", i + 1);
  out += ",err_n_m,err_e_m,err_d_m,err_psi_rad,flags,mixer_saturated\n";
  for (const auto& r : log) {
    out += fmt::format("{}", r.t_s);  // shortest text that reads back exactly
    for (int i = 0; i < 7; ++i) out += fmt::format(",{:.9g}", r.x_ref(i));
    for (int i = 0; i < 7; ++i) out += fmt::format(",{:.9g}", r.x(i));
    out += fmt::format(",{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}", r.attitude.roll_rad,
                       r.attitude.pitch_rad, r.omega_b_radps.x(), r.omega_b_radps.y(),
                       r.omega_b_radps.z());
    out += fmt::format(",{:.9g},{:.9g},{:.9g},{:.9g}", r.command.thrust_N, r.command.roll_rad,
                       r.command.pitch_rad, r.command.yaw_rate_radps);
    for (Eigen::Index i = 0; i < r.rotor_speed_radps.size(); ++i)
      out += fmt::format(",{:.6g}", r.rotor_speed_radps(i));
    out += fmt::format(",{:.9g},{:.9g},{:.9g},{:.9g},{},{}\n", r.error(0), r.error(1), r.error(2),
                       r.error(3), r.flags, r.mixer_saturated ? 1 : 0);
  }
  return out;
}

namespace {
nlohmann::json axes(const AxisStats& a) {
  return {{"north", a.north}, {"east", a.east}, {"down", a.down}, {"3d", a.norm3d}};
}
}  // namespace

nlohmann::json summary_json(const FlightSummary& s, const std::string& scenario,
                            const std::string& controller, const std::string& heading,
                            bool diverged, const std::string& message) {
  nlohmann::json j;
  j["scenario"] = scenario;
  j["controller"] = controller;
  j["heading"] = heading;
  j["rms_error_m"] = axes(s.rms_error_m);
  j["max_abs_error_m"] = axes(s.max_abs_error_m);
  j["max_abs_error_whole_flight_m"] = axes(s.max_abs_error_whole_flight_m);
  j["metrics_start_s"] = s.metrics_start_s;
  j["metrics_end_s"] =
      std::isnan(s.metrics_end_s) ? nlohmann::json() : nlohmann::json(s.metrics_end_s);
  if (s.after_end.samples > 0)
    j["after_metrics_end"] = {{"rms_error_m", axes(s.after_end.rms_error_m)},
                              {"max_abs_error_m", axes(s.after_end.max_abs_error_m)},
                              {"max_abs_heading_error_rad", s.after_end.max_abs_heading_error_rad},
                              {"samples", s.after_end.samples}};
  j["rms_heading_error_rad"] = s.rms_heading_error_rad;
  j["max_abs_heading_error_rad"] = s.max_abs_heading_error_rad;
  j["max_speed_mps"] = s.max_speed_mps;
  j["max_tilt_rad"] = s.max_tilt_rad;
  j["thrust_N"] = {{"min", s.thrust_min_N}, {"max", s.thrust_max_N}};
  j["saturated_fraction"] = s.saturated_fraction;
  j["wall_time_s"] = s.wall_time_s;
  j["realtime_factor"] = s.realtime_factor;
  j["flown_s"] = s.flown_s;
  j["samples"] = s.samples;
  j["diverged"] = diverged;
  if (!message.empty()) j["message"] = message;
  return j;
}

std::string summary_table(const FlightSummary& s, const std::string& title) {
  std::string out = title + "\n";
  out += fmt::format("  {:<26}{:>10}{:>10}{:>10}{:>10}\n", "position error [m]", "north", "east",
                     "down", "3d");
  out += fmt::format("  {:<26}{:>10.4f}{:>10.4f}{:>10.4f}{:>10.4f}\n", "rms", s.rms_error_m.north,
                     s.rms_error_m.east, s.rms_error_m.down, s.rms_error_m.norm3d);
  out += fmt::format("  {:<26}{:>10.4f}{:>10.4f}{:>10.4f}{:>10.4f}\n", "max |error|",
                     s.max_abs_error_m.north, s.max_abs_error_m.east, s.max_abs_error_m.down,
                     s.max_abs_error_m.norm3d);
  const auto& w = s.max_abs_error_whole_flight_m;
  out += fmt::format("  {:<26}{:>10.4f}{:>10.4f}{:>10.4f}{:>10.4f}\n", "max |error| from t = 0",
                     w.north, w.east, w.down, w.norm3d);
  out += fmt::format("  {:<26}{:>10.4f} rms, {:.4f} max\n", "heading error [rad]",
                     s.rms_heading_error_rad, s.max_abs_heading_error_rad);
  if (s.after_end.samples > 0) {
    const AfterMetricsStats& a = s.after_end;
    out += fmt::format("  {:<26}{:>10.4f} rms, {:.4f} max (3d), heading {:.4f} max\n",
                       fmt::format("after {:.4g} s [m]", s.metrics_end_s), a.rms_error_m.norm3d,
                       a.max_abs_error_m.norm3d, a.max_abs_heading_error_rad);
  }
  out += fmt::format("  {:<26}{:>10.3f}\n", "max speed [m/s]", s.max_speed_mps);
  out += fmt::format("  {:<26}{:>10.2f}\n", "max tilt [deg]", s.max_tilt_rad / kDegToRad);
  out += fmt::format("  {:<26}{:>10.2f} .. {:.2f}\n", "thrust command [N]", s.thrust_min_N,
                     s.thrust_max_N);
  out += fmt::format("  {:<26}{:>10.3f}\n", "saturated fraction", s.saturated_fraction);
  out += fmt::format("  {:<26}{:>10.1f} s in {:.3f} s wall ({:.0f}x real time)\n", "flown",
                     s.flown_s, s.wall_time_s, s.realtime_factor);
  return out;
}

std::string gains_text(const LqrResult& r) {
  std::ostringstream s;
  const char* cols[] = {"pn",  "pe",     "pd",     "vn",     "ve",     "vd",
                        "psi", "int_pn", "int_pe", "int_pd", "int_psi"};
  const char* rows[] = {"u_n", "u_e", "u_d", "u_psi"};
  s << "LQR gain K (u~ = -K z, z = (x~, integral of D x~)), " << r.K.rows() << " x " << r.K.cols()
    << ":\n"
    << fmt::format("{:>8}", "");
  for (Eigen::Index j = 0; j < r.K.cols(); ++j) s << fmt::format("{:>9}", cols[j]);
  s << "\n";
  for (Eigen::Index i = 0; i < r.K.rows(); ++i) {
    s << fmt::format("{:>8}", rows[i]);
    for (Eigen::Index j = 0; j < r.K.cols(); ++j) s << fmt::format("{:>9.4f}", r.K(i, j));
    s << "\n";
  }
  s << "closed-loop eigenvalues of A_bar - B_bar K:\n";
  for (Eigen::Index i = 0; i < r.closed_loop_eigenvalues.size(); ++i) {
    const auto l = r.closed_loop_eigenvalues(i);
    s << fmt::format("  {:>10.5f} {:+.5f}i\n", l.real(), l.imag());
  }
  s << fmt::format("relative Riccati residual: {:.3e} ({} sign iterations, {} refinements)\n",
                   r.relative_residual, r.sign_iterations, r.newton_refinements);
  return s.str();
}

nlohmann::json gains_json(const LqrResult& r) {
  auto rows = [](const Eigen::MatrixXd& M) {
    nlohmann::json j = nlohmann::json::array();
    for (Eigen::Index i = 0; i < M.rows(); ++i) {
      nlohmann::json row = nlohmann::json::array();
      for (Eigen::Index k = 0; k < M.cols(); ++k) row.push_back(M(i, k));
      j.push_back(row);
    }
    return j;
  };
  nlohmann::json eig = nlohmann::json::array();
  for (Eigen::Index i = 0; i < r.closed_loop_eigenvalues.size(); ++i)
    eig.push_back({r.closed_loop_eigenvalues(i).real(), r.closed_loop_eigenvalues(i).imag()});
  return {{"K", rows(r.K)},
          {"S", rows(r.S)},
          {"closed_loop_eigenvalues", eig},
          {"relative_residual", r.relative_residual}};
}

}  // namespace flatflight::io
