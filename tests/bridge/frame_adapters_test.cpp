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

}  // namespace
}  // namespace flatflight::bridge
