#include "flatflight/bridge/frame_adapters.h"

#include <gtest/gtest.h>

#include "flatflight/core/errors.h"
#include "flatflight/core/rotation.h"
#include "support/matchers.h"

namespace flatflight::bridge {
namespace {
using Eigen::AngleAxisd;
using Eigen::Quaterniond;
using flatflight::testing::AllNear;

TEST(FrameAdapters, RosEnuFluIsNedFrdAsRep103Says) {
  const FrameAdapter a = ros_enu_flu();
  // ENU (east 1, north 2, up 3) is NED (north 2, east 1, down -3).
  EXPECT_TRUE(AllNear(a.position_ned_m(Vec3(1, 2, 3)), Vec3(2, 1, -3), 1e-15));
  EXPECT_TRUE(AllNear(a.velocity_ned_mps(Vec3(0, 5, 0)), Vec3(5, 0, 0), 1e-15));
  // The identity attitude in ROS faces east, level: in NED a yaw of +90 deg.
  const EulerAngles e =
      euler_from_rotation(a.q_ned_frd(Quaterniond::Identity()).toRotationMatrix());
  EXPECT_NEAR(e.yaw_rad, kPi / 2, 1e-12);
  EXPECT_NEAR(e.roll_rad, 0.0, 1e-12);
  EXPECT_NEAR(e.pitch_rad, 0.0, 1e-12);
  // Turning left in ROS (positive yaw about up) is a negative yaw rate in FRD, and a roll to
  // the right (negative about forward x in FLU) is a positive roll in FRD.
  EXPECT_TRUE(AllNear(a.omega_frd_radps(Vec3(0, 0, 0.3)), Vec3(0, 0, -0.3), 1e-15));
  EXPECT_TRUE(AllNear(a.omega_frd_radps(Vec3(-0.2, 0, 0)), Vec3(-0.2, 0, 0), 1e-15));
  // Facing north in ROS (yaw +90 deg about up) is yaw 0 in NED; a positive FLU pitch (about
  // +y, to the left) dips the nose, a pitch of -0.2 rad in FRD.
  const Quaterniond north_nose_down =
      Quaterniond(AngleAxisd(kPi / 2, Vec3::UnitZ())) * Quaterniond(AngleAxisd(0.2, Vec3::UnitY()));
  const EulerAngles n = euler_from_rotation(a.q_ned_frd(north_nose_down).toRotationMatrix());
  EXPECT_NEAR(n.yaw_rad, 0.0, 1e-12);
  EXPECT_NEAR(n.pitch_rad, -0.2, 1e-12);
  EXPECT_NEAR(n.roll_rad, 0.0, 1e-12);
}

TEST(FrameAdapters, ViconZUpAndOptiTrackYUpLabs) {
  // Vicon, Z up, the lab's +x towards north: (x, y, z) = (north, west, up).
  const FrameAdapter vicon = make_frame_adapter(*parse_axis("+x"), *parse_axis("+z"),
                                                *parse_axis("+x"), *parse_axis("+z"));
  EXPECT_TRUE(AllNear(vicon.position_ned_m(Vec3(1, 2, 3)), Vec3(1, -2, -3), 1e-15));
  // OptiTrack Motive, Y up, +x north: east = x cross y = +z, so (x, y, z) = (north, up, east);
  // a rigid body declared with forward +x and up +y.
  const FrameAdapter opti = make_frame_adapter(*parse_axis("+x"), *parse_axis("+y"),
                                               *parse_axis("+x"), *parse_axis("+y"));
  EXPECT_TRUE(AllNear(opti.position_ned_m(Vec3(1, 2, 3)), Vec3(1, 3, -2), 1e-15));
  const EulerAngles level =
      euler_from_rotation(opti.q_ned_frd(Quaterniond::Identity()).toRotationMatrix());
  EXPECT_NEAR(level.yaw_rad, 0.0, 1e-12);
  EXPECT_NEAR(level.roll_rad, 0.0, 1e-12);
  // Every adapter's matrices are rotations (no reflection slips in).
  for (const FrameAdapter* a : {&vicon, &opti}) {
    EXPECT_NEAR(a->R_ned_world.determinant(), 1.0, 1e-15);
    EXPECT_NEAR(a->R_body_frd.determinant(), 1.0, 1e-15);
  }
}

TEST(FrameAdapters, BodyRatesAreTheRatesOfTheAttitudeTheyGive) {
  // For every lab convention: a tracked body at some attitude turning at some rate in its own
  // axes; the FRD rate the adapter gives must be the rate at which its NED-FRD attitude turns
  // (from two attitudes 1 ms apart), and a turn about the body's own up axis is a yaw to the
  // left (negative r, FRD's z points down).
  const std::vector<std::pair<const char*, FrameAdapter>> labs = {
      {"ros", ros_enu_flu()},
      {"vicon z-up", make_frame_adapter(*parse_axis("+x"), *parse_axis("+z"), *parse_axis("+x"),
                                        *parse_axis("+z"))},
      {"optitrack y-up", make_frame_adapter(*parse_axis("+x"), *parse_axis("+y"), *parse_axis("+x"),
                                            *parse_axis("+y"))},
      {"y-up, forward -z", make_frame_adapter(*parse_axis("-z"), *parse_axis("+y"),
                                              *parse_axis("-z"), *parse_axis("+y"))}};
  const Quaterniond q_wb(AngleAxisd(0.7, Vec3(0.3, -0.5, 0.8).normalized()));
  const Vec3 w_b(0.4, -1.1, 0.6);
  const double dt = 1e-3;
  for (const auto& [name, a] : labs) {
    const Quaterniond q0 = a.q_ned_frd(q_wb);
    const Quaterniond q1 =
        a.q_ned_frd(q_wb * Quaterniond(AngleAxisd(w_b.norm() * dt, w_b.normalized())));
    const Eigen::AngleAxisd d(q0.conjugate() * q1);
    EXPECT_TRUE(AllNear(a.omega_frd_radps(w_b), d.axis() * d.angle() / dt, 1e-9)) << name;
    // The body's own up axis in its axes is R_body_frd's -z column: a turn about it.
    const Vec3 up_b = -a.R_body_frd.col(2);
    EXPECT_TRUE(AllNear(a.omega_frd_radps(up_b), Vec3(0, 0, -1), 1e-12)) << name;
  }
}

TEST(FrameAdapters, BadAxesAreErrors) {
  EXPECT_FALSE(parse_axis("+w"));
  EXPECT_FALSE(parse_axis("xx"));
  EXPECT_TRUE(parse_axis("-y"));
  EXPECT_TRUE(flatflight::testing::ThrowsWithMessage<ConfigError>(
      [] {
        make_frame_adapter(*parse_axis("+z"), *parse_axis("-z"), *parse_axis("+x"),
                           *parse_axis("+z"));
      },
      "world north axis and up axis are not allowed to be parallel"));
}

TEST(FrameAdapters, TheMocapFramePresetsPointNorthEastAndUpWhereTheirSystemsDo) {
  // A vehicle 1 m north, 2 m east, 3 m up, facing east (heading 90 deg), in each frame.
  const Vec3 p_ned(1.0, 2.0, -3.0);
  const Eigen::Quaterniond q_ned(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()));
  struct Case {
    WorldFrame frame;
    Vec3 p_world, forward_world;  // where the body's forward axis points
    Vec3 body_forward;            // the rigid body's forward axis in its own coordinates
  };
  const Case cases[] = {
      {WorldFrame::kZUp, {1.0, -2.0, 3.0}, {0.0, -1.0, 0.0}, Vec3::UnitX()},  // east is -y
      {WorldFrame::kYUp, {1.0, 3.0, 2.0}, {0.0, 0.0, 1.0}, Vec3::UnitX()},    // east is +z
      {WorldFrame::kEnu, {2.0, 1.0, 3.0}, {1.0, 0.0, 0.0}, Vec3::UnitX()},
      {WorldFrame::kNed, {1.0, 2.0, -3.0}, {0.0, 1.0, 0.0}, Vec3::UnitX()}};
  for (const Case& c : cases) {
    SCOPED_TRACE(enum_name(c.frame));
    const FrameAdapter a = frame_adapter(c.frame);
    EXPECT_TRUE(position_world_m(a, p_ned).isApprox(c.p_world, 1e-12));
    const Eigen::Quaterniond q_w = q_world_body(a, q_ned);
    EXPECT_TRUE((q_w * c.body_forward).isApprox(c.forward_world, 1e-12));
    // And back into NED / FRD.
    EXPECT_TRUE(a.position_ned_m(c.p_world).isApprox(p_ned, 1e-12));
    EXPECT_NEAR(a.q_ned_frd(q_w).angularDistance(q_ned), 0.0, 1e-9);
  }
  EXPECT_EQ(parse_enum<WorldFrame>("y_up"), WorldFrame::kYUp);
}

}  // namespace
}  // namespace flatflight::bridge
