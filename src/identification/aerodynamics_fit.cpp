#include "flatflight/identification/aerodynamics_fit.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>

#include "flatflight/core/rotation.h"
#include "flatflight/core/validation.h"

namespace flatflight::identification {

std::string FitOptions::validate() const {
  if (!(smooth_rows >= 1 && smooth_rows <= 101 && smooth_rows % 2 == 1))
    return "smooth_rows = " + std::to_string(smooth_rows) + " must be odd, in [1, 101]";
  return first_error(
      {check_positive("mass_kg", mass_kg), check_positive("gravity_mps2", gravity_mps2),
       check_range("max_lag_s", max_lag_s, 0.0, 1.0, "must be in [0, 1] s"),
       check_range("lag_step_s", lag_step_s, 1e-4, 0.1, "must be in [1e-4, 0.1] s")});
}

namespace {

void require(bool ok, const std::string& message) {
  if (!ok) throw IdentificationError(message);
}

/// Centred moving average of width w over rows [h, n - h) (h = w / 2); rows outside keep x.
template <class T>
std::vector<T> smoothed(const std::vector<T>& x, int w) {
  std::vector<T> out = x;
  const int n = static_cast<int>(x.size()), h = w / 2;
  for (int i = h; i < n - h; ++i) {
    T sum = x[static_cast<std::size_t>(i - h)];
    for (int j = i - h + 1; j <= i + h; ++j) sum = sum + x[static_cast<std::size_t>(j)];
    out[static_cast<std::size_t>(i)] = sum * (1.0 / w);
  }
  return out;
}

/// x at time t by linear interpolation (t inside the log).
double at(const std::vector<double>& t, const std::vector<double>& x, double s) {
  const auto it = std::upper_bound(t.begin(), t.end(), s);
  const std::size_t j =
      std::clamp<std::size_t>(static_cast<std::size_t>(it - t.begin()), 1, t.size() - 1);
  const double f = (s - t[j - 1]) / (t[j] - t[j - 1]);
  return x[j - 1] + f * (x[j] - x[j - 1]);
}

/// The delay in [0, max] that best explains each channel's flown values by its commanded ones
/// shifted, the squared errors of all channels summed (least squares).
struct Channel {
  const std::vector<double>& commanded;
  std::vector<double> flown;
};
double delay_fit(const std::vector<double>& t, const std::vector<Channel>& channels,
                 const FitOptions& o) {
  double best = 0.0, best_cost = std::numeric_limits<double>::infinity();
  for (double lag = 0.0; lag <= o.max_lag_s + 1e-12; lag += o.lag_step_s) {
    double cost = 0.0;
    for (const Channel& c : channels)
      for (std::size_t i = 0; i < t.size(); ++i)
        if (t[i] >= t.front() + o.max_lag_s) {
          const double e = c.flown[i] - at(t, c.commanded, t[i] - lag);
          cost += e * e;
        }
    if (cost < best_cost) best_cost = cost, best = lag;
  }
  return best;
}

}  // namespace

AerodynamicsFit fit_aerodynamics(const LogSamples& log, const FitOptions& o) {
  if (auto m = o.validate(); !m.empty()) throw IdentificationError("identify: " + m);
  const std::size_t n = log.t_s.size();
  require(n >= 50, fmt::format("the log has {} rows; at least 50 are needed", n));
  require(log.v_ned_mps.size() == n && log.attitude.size() == n && log.thrust_cmd_N.size() == n,
          "the log's columns differ in length");
  for (std::size_t i = 0; i < n; ++i) {
    require(std::isfinite(log.t_s[i]) && log.v_ned_mps[i].allFinite() &&
                std::isfinite(log.attitude[i].roll_rad) &&
                std::isfinite(log.attitude[i].pitch_rad) &&
                std::isfinite(log.attitude[i].yaw_rad) && std::isfinite(log.thrust_cmd_N[i]),
            fmt::format("row {} (t = {}): a value is not finite", i + 1, log.t_s[i]));
    require(i == 0 || log.t_s[i] > log.t_s[i - 1],
            fmt::format("t_s: row {} ({}) is not after the row before", i + 1, log.t_s[i]));
  }
  const double period = (log.t_s.back() - log.t_s.front()) / static_cast<double>(n - 1);

  // Acceleration by central differences; the rotation of each row.
  std::vector<Vec3> a(n, Vec3::Zero());
  for (std::size_t i = 1; i + 1 < n; ++i)
    a[i] = (log.v_ned_mps[i + 1] - log.v_ned_mps[i - 1]) / (log.t_s[i + 1] - log.t_s[i - 1]);
  std::vector<Mat3> R(n);
  for (std::size_t i = 0; i < n; ++i) R[i] = rotation_ib(log.attitude[i]);

  const std::size_t skip = static_cast<std::size_t>(o.smooth_rows / 2) + 1 +
                           static_cast<std::size_t>(std::ceil(o.max_lag_s / period));
  require(n > 2 * skip + 30, "the log is too short for the lag grid and the smoothing");
  // Per row, body-frame target y (3) and regressors (s, dx, dy, dz, k) that do not depend on tau
  // but the thrust's column.
  std::vector<Vec3> y(n), vb(n), qb(n);
  for (std::size_t i = 0; i < n; ++i) {
    y[i] = R[i].transpose() * (a[i] - o.gravity_mps2 * Vec3::UnitZ());
    vb[i] = R[i].transpose() * log.v_ned_mps[i];
    qb[i] = log.v_ned_mps[i].norm() * vb[i];
  }
  const int w = o.smooth_rows;
  const std::vector<Vec3> ys = smoothed(y, w), vbs = smoothed(vb, w), qbs = smoothed(qb, w);

  // The rows' target b and the drag columns of A (1-4) do not depend on the lag; each drag
  // coefficient must be excited: an rms speed of 0.5 m/s along its body axis (and 0.5 m^2/s^2
  // of |v| v for k), else its column is noise and its number made up.
  const std::size_t rows = n - 2 * skip;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(3 * rows), 5);
  Eigen::VectorXd b(static_cast<Eigen::Index>(3 * rows));
  for (std::size_t r = 0; r < rows; ++r) {
    const std::size_t i = skip + r;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Index row = static_cast<Eigen::Index>(3 * r) + k;
      b(row) = ys[i](k);
      A(row, 1 + k) = -vbs[i](k);
      A(row, 4) = -qbs[i](k);
    }
  }
  const double per_row = std::sqrt(static_cast<double>(rows));
  const char* names[] = {"d_x (speed along body x)", "d_y (speed along body y)",
                         "d_z (speed along body z)", "k (speed)"};
  for (int c = 0; c < 4; ++c) {
    const double rms = A.col(1 + c).norm() / per_row;
    require(rms >= 0.5, fmt::format("the flight does not excite {}: rms {:.3g}, at least 0.5 "
                                    "needed; fly faster along every body axis",
                                    names[c], rms));
  }
  AerodynamicsFit best;
  best.residual_rms_mps2 = std::numeric_limits<double>::infinity();
  Eigen::VectorXd plain = Eigen::VectorXd::Zero(5);
  plain(0) = 1.0;
  std::vector<double> thrust(n);
  for (double tau = 0.0; tau <= o.max_lag_s + 1e-12; tau += o.lag_step_s) {
    // The lagged thrust: the command held over each period through exp(-dt / tau); it fills the
    // thrust scale's column (the z rows).
    thrust[0] = log.thrust_cmd_N[0];
    for (std::size_t i = 1; i < n; ++i) {
      const double dt = log.t_s[i] - log.t_s[i - 1];
      const double decay = tau > 0.0 ? std::exp(-dt / tau) : 0.0;
      thrust[i] = log.thrust_cmd_N[i - 1] + (thrust[i - 1] - log.thrust_cmd_N[i - 1]) * decay;
    }
    const std::vector<double> ts = smoothed(thrust, w);
    for (std::size_t r = 0; r < rows; ++r)
      A(static_cast<Eigen::Index>(3 * r) + 2, 0) = -ts[skip + r] / o.mass_kg;
    const Eigen::VectorXd theta = A.colPivHouseholderQr().solve(b);
    const double rms = std::sqrt((A * theta - b).squaredNorm() / static_cast<double>(b.size()));
    if (rms < best.residual_rms_mps2) {
      best.residual_rms_mps2 = rms;
      best.thrust_scale = theta(0);
      best.rotor_drag_b_per_s = theta.segment<3>(1);
      best.quadratic_per_m = theta(4);
      best.thrust_lag_s = tau;
      best.unexplained_rms_mps2 =
          std::sqrt((A * plain - b).squaredNorm() / static_cast<double>(b.size()));
    }
  }
  best.rows = rows;
  best.attitude_lag_s = std::numeric_limits<double>::quiet_NaN();
  if (log.roll_cmd_rad.size() == n && log.pitch_cmd_rad.size() == n) {
    std::vector<Channel> channels = {{log.roll_cmd_rad, std::vector<double>(n)},
                                     {log.pitch_cmd_rad, std::vector<double>(n)}};
    for (std::size_t i = 0; i < n; ++i) {
      channels[0].flown[i] = log.attitude[i].roll_rad;
      channels[1].flown[i] = log.attitude[i].pitch_rad;
    }
    best.attitude_lag_s = delay_fit(log.t_s, channels, o);
  }
  return best;
}

std::vector<std::string> fitted_keys(const AerodynamicsFit& f, const FitOptions& o,
                                     double period_s) {
  const auto nonneg = [](double x) { return std::max(x, 0.0); };
  std::vector<std::string> keys = {
      fmt::format("vehicle.mass_kg={:.4g}", o.mass_kg / f.thrust_scale),
      fmt::format("controller.drag_compensation_b_per_s=[{:.4g}, {:.4g}, {:.4g}]",
                  nonneg(f.rotor_drag_b_per_s.x()), nonneg(f.rotor_drag_b_per_s.y()),
                  nonneg(f.rotor_drag_b_per_s.z())),
      fmt::format("controller.drag_compensation_quadratic_per_m={:.4g}", nonneg(f.quadratic_per_m)),
      fmt::format("controller.disturbance.thrust_lag_s={:.4g}", f.thrust_lag_s),
      fmt::format("controller.thrust_lead_s={:.4g}", f.thrust_lag_s + 0.5 * period_s)};
  if (std::isfinite(f.attitude_lag_s))
    keys.push_back(fmt::format("controller.tilt_lead_s={:.4g}", f.attitude_lag_s));
  return keys;
}

}  // namespace flatflight::identification
