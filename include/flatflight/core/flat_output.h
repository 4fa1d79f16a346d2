#pragma once
// The flat output y = (pn, pe, pd, psi) of the paper (Sec. III) with the derivatives the
// flatness map needs: acceleration for the thrust and tilt, jerk for the yaw-rate command of
// eq. (23) and the body rates, snap for full angular feed-forward.

#include "flatflight/core/types.h"

namespace flatflight {

struct FlatOutput {
  double t_s = 0.0;                ///< time [s]
  Vec3 p_ned_m = Vec3::Zero();     ///< position, NED [m]
  Vec3 v_ned_mps = Vec3::Zero();   ///< velocity, NED [m/s]
  Vec3 a_ned_mps2 = Vec3::Zero();  ///< acceleration, NED [m/s^2]
  Vec3 j_ned_mps3 = Vec3::Zero();  ///< jerk, NED [m/s^3]
  Vec3 s_ned_mps4 = Vec3::Zero();  ///< snap, NED [m/s^4]
  double psi_rad = 0.0;            ///< heading, not wrapped (continuous) [rad]
  double psi_rate_radps = 0.0;     ///< heading rate [rad/s]
  double psi_accel_radps2 = 0.0;   ///< heading acceleration [rad/s^2]
};

}  // namespace flatflight
