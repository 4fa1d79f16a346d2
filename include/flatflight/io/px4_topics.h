#pragma once
// A PX4 flight log's topics, exported from the ULog by pyulog's `ulog2csv` (one CSV per topic,
// PREFIX_<topic>_<instance>.csv, arrays as `q[0]`...), turned into the columns of flatflight's
// log.csv that `identify` reads:
//   vehicle_local_position_0:  timestamp [us], vx, vy, vz (NED [m/s])   -> t_s, vn/ve/vd_mps
//   vehicle_attitude_0:        timestamp, q[0..3] (FRD to NED, w x y z)  -> roll/pitch/psi_rad
//   vehicle_thrust_setpoint_0: timestamp, xyz[2] (normalised, -1 up)     -> thrust_cmd_N
//   vehicle_attitude_setpoint_0 (optional): timestamp, q_d[0..3]        -> roll/pitch_cmd_rad
// on the local position's times (from the first at which every topic has a sample): the
// attitude interpolated (slerp), the setpoints held since their last sample, as the firmware
// holds them. The thrust in newtons is the thrust curve's (PX4's THR_MDL_FAC = f):
//   T = T_max ((1 - f) u + f u^2),  u = -xyz[2].

#include <map>
#include <string>
#include <vector>

namespace flatflight::io {

struct Px4ThrustCurve {
  double max_thrust_N = 0.0;  ///< the vehicle's largest collective thrust [N], > 0
  double curve_factor = 0.0;  ///< THR_MDL_FAC, in [0, 1]
};

/// The log.csv columns t_s, vn_mps, ve_mps, vd_mps, roll_rad, pitch_rad, psi_rad,
/// thrust_cmd_N, and roll_cmd_rad, pitch_cmd_rad when the attitude setpoint was logged; t_s
/// from the local position's first sample. Throws ConfigError naming a missing file or column,
/// a bad number, times that go back, or topics that never overlap.
std::map<std::string, std::vector<double>> read_px4_topics(const std::string& prefix,
                                                           const Px4ThrustCurve& thrust);

}  // namespace flatflight::io
