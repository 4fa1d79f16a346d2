#pragma once
// The mixer (control allocation): collective thrust and body moments -> rotor speeds.
//
//   [T; l; m; n] = A f,   A(:, i) = (1, -y_i, x_i, -s_i km/kf),   f_i = kf w_i^2.
//
// Moments of a rotor thrust -f_i e3 at r_i = (x_i, y_i, z_i): r_i x (-f_i e3) = (-y_i f_i, x_i f_i,
// 0). The request is met by the pseudo-inverse of A. When a rotor would leave [f_min, f_max]:
//   thrust_first  the collective thrust is kept first, then roll and pitch (scaled down
//                 together), and yaw takes what room is left;
//   airmode       roll and pitch come first: the collective is shifted (along the thrust
//                 column of the pseudo-inverse, which makes no moment) until they fit, and
//                 scaled only when even the whole band [f_min, f_max] is too narrow for them;
//                 then yaw takes what room is left. Near idle (a dive, a flip, the top of a
//                 loop) the vehicle keeps its attitude authority at the price of some extra
//                 thrust, as Betaflight's airmode does.

#include <Eigen/Core>

#include "flatflight/sim/airframe.h"

namespace flatflight::sim {

struct MixerOutput {
  RotorVector speed_cmd_radps;  ///< commanded rotor speeds [rad/s]
  bool saturated = false;       ///< the request could not be met in full
  double rp_scale = 1.0;        ///< fraction of the roll/pitch moments delivered
  double yaw_scale = 1.0;       ///< fraction of the yaw moment delivered
};

class Mixer {
 public:
  /// kf_believed_N_per_radps2: the thrust constant the on-board firmware assumes (may differ
  /// from the plant's, for model-mismatch studies).
  Mixer(const AirframeParams& airframe, double kf_believed_N_per_radps2);

  /// Allocates thrust [N] and moments (l, m, n) [N m]. Never allocates.
  MixerOutput mix(double thrust_N, const Vec3& moments_b_Nm) const;

  /// Wrench (T, l, m, n) produced by rotor thrusts f [N] (the forward map, true constants).
  Eigen::Vector4d wrench_from_thrusts(const RotorVector& f_N) const;
  /// Allocation matrix A, 4 x N.
  const Eigen::Matrix<double, 4, Eigen::Dynamic, 0, 4, kMaxRotors>& allocation() const {
    return A_;
  }
  /// Its pseudo-inverse A^+, N x 4: the rotor thrusts of an unsaturated request.
  const Eigen::Matrix<double, Eigen::Dynamic, 4, 0, kMaxRotors, 4>& allocation_inverse() const {
    return A_pinv_;
  }

 private:
  template <int N>
  MixerOutput mix_rotors(double thrust_N, const Vec3& moments_b_Nm) const;

  int n_;
  double kf_;
  AirframeParams::MixerPriority priority_;
  double f_min_, f_max_;
  Eigen::Matrix<double, 4, Eigen::Dynamic, 0, 4, kMaxRotors> A_;
  Eigen::Matrix<double, Eigen::Dynamic, 4, 0, kMaxRotors, 4> A_pinv_;
};

/// Rotor speeds [rad/s] to wrench (T, l, m, n) with the given constants (plant side).
Eigen::Vector4d rotor_wrench(const AirframeParams& airframe, const RotorVector& speed_radps);

}  // namespace flatflight::sim
