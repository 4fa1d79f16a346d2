#pragma once
// Identification from a flight log: the drag, the thrust scale and the lags the controller's
// keys take (controller.drag_compensation_*, vehicle.mass_kg, controller.disturbance.
// thrust_lag_s, controller.thrust_lead_s, controller.tilt_lead_s), fitted by least squares.
//
// Model, per log row, in the body frame of the flown attitude R (ZYX from roll, pitch, psi):
//   R^T (a - g e3) = -(s T_lag / m) e3 - D v_b - k |v| v_b,   v_b = R^T v
// with a = dv/dt, T_lag the commanded thrust through a first-order lag tau, m the mass the
// controller believes (its thrust command's unit), s the thrust scale (the vehicle's thrust
// acceleration over the believed: m / s is the mass to tell it), D = diag(d_x, d_y, d_z) the
// mass-normalised rotor drag [1/s] and k the quadratic airframe drag rho C_d A / (2 m) [1/m]
// (the linear model of environment.h, and of the controller's compensation). For each tau of
// a grid the five coefficients (s, d_x, d_y, d_z, k) are linear: the tau with the smallest
// residual wins. Acceleration comes from central differences of the logged velocity; target
// and regressors are smoothed by the same centred moving average, which leaves the linear
// relation between them exact. The attitude loop's lag is the delay that best explains the
// flown roll and pitch by the commanded ones (the same least squares as python -m
// flatflight.identify).
//
// Preconditions: rows at increasing times, a roughly constant period; a flight that excites
// what is fitted (speed along each body axis, thrust changes); an unexcited coefficient makes
// the fit singular (IdentificationError naming it), never a made-up number.

#include <string>
#include <vector>

#include "flatflight/core/errors.h"
#include "flatflight/core/rotation.h"
#include "flatflight/core/types.h"

namespace flatflight::identification {

/// Bad input to a fit (too few rows, non-finite values, nothing excited): the message names
/// the column or coefficient.
class IdentificationError : public Error {
 public:
  using Error::Error;
};

struct LogSamples {
  std::vector<double> t_s;
  std::vector<Vec3> v_ned_mps;
  std::vector<EulerAngles> attitude;                ///< flown (roll, pitch, yaw) [rad]
  std::vector<double> thrust_cmd_N;                 ///< commanded collective thrust [N]
  std::vector<double> roll_cmd_rad, pitch_cmd_rad;  ///< commanded angles (may be empty)
};

struct FitOptions {
  double mass_kg = 0.0;  ///< the mass the controller believed when it commanded the thrust
  double gravity_mps2 = 9.80665;
  double max_lag_s = 0.15;  ///< the grid of thrust lags and attitude delays: [0, max_lag_s]
  double lag_step_s = 0.002;
  int smooth_rows = 5;  ///< odd width of the moving average (1: none)
  std::string validate() const;
};

struct AerodynamicsFit {
  double thrust_scale = 1.0;               ///< s
  Vec3 rotor_drag_b_per_s = Vec3::Zero();  ///< diag(D) [1/s]
  double quadratic_per_m = 0.0;            ///< k [1/m]
  double thrust_lag_s = 0.0;               ///< tau [s]
  double attitude_lag_s = 0.0;             ///< NaN when no angle commands were given
  double residual_rms_mps2 = 0.0;          ///< per axis, after the fit
  double unexplained_rms_mps2 = 0.0;       ///< the same with s = 1 and no drag: what was learnt
  std::size_t rows = 0;                    ///< rows used
};

/// Fits the model above. Throws IdentificationError for bad input.
AerodynamicsFit fit_aerodynamics(const LogSamples& log, const FitOptions& options);

/// The configuration keys a fit sets, as `--set` arguments (one per line), for a vehicle whose
/// believed mass is options.mass_kg and whose command period is period_s.
std::vector<std::string> fitted_keys(const AerodynamicsFit& fit, const FitOptions& options,
                                     double period_s);

}  // namespace flatflight::identification
