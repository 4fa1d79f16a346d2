#pragma once
// Frames of the outside world into flatflight's NED / FRD (docs/notation.md).
//
// A motion-capture or ROS world frame is declared by which of its axes points north and which
// points up; the rest follows: east = north x up, down = -up, so
//   R_ned_w = [n^T; (n x u)^T; -u^T]      (rows: the world axes' components of N, E, D).
// A tracked body's own axes are declared by which of them points forward and which up:
//   R_b_frd = [f, d x f, d] with d = -u   (columns: F, R, D in the body's axes).
// Then p_ned = R_ned_w p_w, v_ned = R_ned_w v_w and R_ned_frd = R_ned_w R_w_b R_b_frd.
// Common declarations: ROS ENU world (north +y, up +z) with an FLU body (forward +x, up +z);
// Vicon (Z up; north is whichever horizontal axis the lab aligned with north); OptiTrack
// Motive (Y up; for example north +x, which makes east = +x cross +y = +z).

#include <Eigen/Geometry>
#include <optional>
#include <span>
#include <string>

#include "flatflight/core/enum_names.h"
#include "flatflight/core/types.h"

namespace flatflight::bridge {

/// One of the six signed axes "+x", "-x", "+y", "-y", "+z", "-z".
struct Axis {
  Vec3 unit = Vec3::UnitX();
};
/// Parses "+x" ... "-z" (also "x", "y", "z"); nullopt otherwise.
std::optional<Axis> parse_axis(const std::string& s);

struct FrameAdapter {
  Mat3 R_ned_world = Mat3::Identity();  ///< world vectors -> NED
  Mat3 R_body_frd = Mat3::Identity();   ///< FRD vectors -> the tracked body's own axes
  Vec3 position_ned_m(const Vec3& p_world_m) const { return R_ned_world * p_world_m; }
  Vec3 velocity_ned_mps(const Vec3& v_world_mps) const { return R_ned_world * v_world_mps; }
  /// The attitude body FRD -> NED from the tracked body's attitude body -> world.
  Eigen::Quaterniond q_ned_frd(const Eigen::Quaterniond& q_world_body) const;
  /// Body rates in FRD from rates in the tracked body's axes.
  Vec3 omega_frd_radps(const Vec3& omega_body_radps) const {
    return R_body_frd.transpose() * omega_body_radps;
  }
};

/// Throws ConfigError naming the argument when the two axes of a pair are parallel.
FrameAdapter make_frame_adapter(const Axis& world_north, const Axis& world_up,
                                const Axis& body_forward, const Axis& body_up);

/// ROS REP 103: ENU world, FLU body.
FrameAdapter ros_enu_flu();

/// The world frames a motion-capture system streams in (link.mocap.frame), each with the body
/// axes of a rigid body made with the vehicle facing north:
///   z_up  Vicon, Qualisys, OptiTrack set to Z up: north +x, up +z; body forward +x, up +z
///   y_up  OptiTrack Motive's default: north +x, up +y (east +z); body forward +x, up +y
///   enu   ROS (a mocap bridge's ENU): north +y, up +z; body FLU
///   ned   already NED / FRD
enum class WorldFrame { kZUp, kYUp, kEnu, kNed };
std::span<const EnumName<WorldFrame>> enum_names(WorldFrame);
FrameAdapter frame_adapter(WorldFrame frame);
/// The other way: a pose in NED / FRD as the frame's tracker reports it.
Vec3 position_world_m(const FrameAdapter& a, const Vec3& p_ned_m);
Eigen::Quaterniond q_world_body(const FrameAdapter& a, const Eigen::Quaterniond& q_ned_frd);

}  // namespace flatflight::bridge
