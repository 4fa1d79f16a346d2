#include "flatflight/bridge/frame_adapters.h"

#include <cmath>

#include "flatflight/core/errors.h"

namespace flatflight::bridge {

std::optional<Axis> parse_axis(const std::string& s) {
  if (s.empty() || s.size() > 2) return std::nullopt;
  double sign = 1.0;
  std::string name = s;
  if (s.size() == 2) {
    if (s[0] != '+' && s[0] != '-') return std::nullopt;
    sign = s[0] == '-' ? -1.0 : 1.0;
    name = s.substr(1);
  }
  Axis a;
  if (name == "x")
    a.unit = sign * Vec3::UnitX();
  else if (name == "y")
    a.unit = sign * Vec3::UnitY();
  else if (name == "z")
    a.unit = sign * Vec3::UnitZ();
  else
    return std::nullopt;
  return a;
}

Eigen::Quaterniond FrameAdapter::q_ned_frd(const Eigen::Quaterniond& q_world_body) const {
  return Eigen::Quaterniond(R_ned_world * q_world_body.toRotationMatrix() * R_body_frd)
      .normalized();
}

FrameAdapter make_frame_adapter(const Axis& north, const Axis& up, const Axis& forward,
                                const Axis& body_up) {
  if (std::abs(north.unit.dot(up.unit)) > 0.5)
    throw ConfigError("world north axis and up axis are not allowed to be parallel");
  if (std::abs(forward.unit.dot(body_up.unit)) > 0.5)
    throw ConfigError("body forward axis and up axis are not allowed to be parallel");
  FrameAdapter a;
  const Vec3 n = north.unit, u = up.unit;
  a.R_ned_world.row(0) = n.transpose();
  a.R_ned_world.row(1) = n.cross(u).transpose();
  a.R_ned_world.row(2) = -u.transpose();
  const Vec3 f = forward.unit, d = -body_up.unit;
  a.R_body_frd.col(0) = f;
  a.R_body_frd.col(1) = d.cross(f);
  a.R_body_frd.col(2) = d;
  return a;
}

FrameAdapter ros_enu_flu() {
  return make_frame_adapter(*parse_axis("+y"), *parse_axis("+z"), *parse_axis("+x"),
                            *parse_axis("+z"));
}

std::span<const EnumName<WorldFrame>> enum_names(WorldFrame) {
  static constexpr EnumName<WorldFrame> kNames[] = {{WorldFrame::kZUp, "z_up"},
                                                    {WorldFrame::kYUp, "y_up"},
                                                    {WorldFrame::kEnu, "enu"},
                                                    {WorldFrame::kNed, "ned"}};
  return kNames;
}

FrameAdapter frame_adapter(WorldFrame frame) {
  const auto axis = [](const char* s) { return *parse_axis(s); };
  switch (frame) {
    case WorldFrame::kZUp:
      return make_frame_adapter(axis("+x"), axis("+z"), axis("+x"), axis("+z"));
    case WorldFrame::kYUp:
      return make_frame_adapter(axis("+x"), axis("+y"), axis("+x"), axis("+y"));
    case WorldFrame::kEnu:
      return ros_enu_flu();
    case WorldFrame::kNed:
      break;
  }
  return FrameAdapter{};
}

Vec3 position_world_m(const FrameAdapter& a, const Vec3& p_ned_m) {
  return a.R_ned_world.transpose() * p_ned_m;
}

Eigen::Quaterniond q_world_body(const FrameAdapter& a, const Eigen::Quaterniond& q_ned_frd) {
  return Eigen::Quaterniond(a.R_ned_world.transpose() * q_ned_frd.toRotationMatrix() *
                            a.R_body_frd.transpose())
      .normalized();
}

}  // namespace flatflight::bridge
