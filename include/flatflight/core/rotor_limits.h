#pragma once
// The rotors as a path must respect them. The path's wrench, the collective thrust T and the
// body torque tau = J omega' + omega x J omega of the full flatness map (full_flatness_map.h),
// reaches the rotors through the allocation the vehicle's mixer uses when nothing saturates,
//   f = A^+ (T, tau),   A(:, i) = (1, -y_i, x_i, -s_i km/kf)   (sim/mixer.h),
// and rotor i turns at w_i = sqrt(f_i / kf). Each rotor's speed must stay inside [w_min, w_max]
// narrowed at both ends by a margin m of the range, [w_min + m dw, w_max - m dw], the room the
// feedback needs (feasibility.h reads m from PathLimits::rotor_margin). A speed range rather
// than a thrust range: a vehicle of thrust-to-weight 10 hovers at a tenth of its top thrust but
// a third of its top speed.

#include <Eigen/Core>
#include <string>

#include "flatflight/core/flight_log.h"
#include "flatflight/core/types.h"

namespace flatflight {

struct RotorLimits {
  /// A^+: rotor thrusts [N] from (T [N], tau_b [N m]), one row per rotor; no rows: the rotors
  /// are not known (then only the collective thrust is checked).
  Eigen::Matrix<double, Eigen::Dynamic, 4, 0, kMaxRotors, 4> thrust_from_wrench;
  double kf_N_per_radps2 = 0.0;  ///< f = kf w^2 [N/(rad/s)^2]
  double min_speed_radps = 0.0;  ///< idle [rad/s]
  double max_speed_radps = 0.0;  ///< top speed [rad/s]

  bool known() const { return thrust_from_wrench.rows() > 0; }
  /// Empty when valid (unknown, or 4 to kMaxRotors finite rows with 0 <= min < max speed and
  /// kf > 0), else a message naming the field.
  std::string validate() const;
  /// Each rotor's thrust [N] for the wrench (negative: the rotor would have to pull).
  RotorVector thrusts_N(double thrust_N, const Vec3& torque_b_Nm) const;
  /// The speed [rad/s] of a rotor thrust: sqrt(f / kf), and -sqrt(-f / kf) for a pull, so
  /// that a rotor below idle reads below min_speed_radps whatever its sign.
  double speed_radps(double rotor_thrust_N) const;
  /// The speed range [rad/s] left after the margin (a fraction of w_max - w_min taken off each
  /// end; precondition 0 <= margin < 0.5).
  double lowest_speed_radps(double margin) const;
  double highest_speed_radps(double margin) const;
};

}  // namespace flatflight
