#include "flatflight/mocap/vrpn_protocol.h"

#include <gtest/gtest.h>

#include <cstring>

namespace flatflight::mocap {
namespace {

std::vector<std::uint8_t> bytes(std::initializer_list<int> v) {
  std::vector<std::uint8_t> b;
  for (int x : v) b.push_back(static_cast<std::uint8_t>(x));
  return b;
}

// A server's stream written out by hand from the protocol's description (vrpn_Connection.C's
// marshall_message, vrpn_Tracker.C's encode_to), not by the encoder under test.
std::vector<std::uint8_t> hand_written_stream() {
  const char cookie[] = "vrpn: ver. 07.38  0";
  std::vector<std::uint8_t> s(cookie, cookie + sizeof cookie);  // with its zero
  s.resize(24, 0);
  // Sender 3 is "Rigid1": length 24 + 4 + 7 = 35, type -1, sender field 3, seq 0, padded to 40.
  auto desc =
      bytes({0, 0, 0, 35, 0, 0, 0, 0, 0,   0,   0,   0,   0,   0,   0, 3, 0xFF, 0xFF, 0xFF, 0xFF,
             0, 0, 0, 0,  0, 0, 0, 7, 'R', 'i', 'g', 'i', 'd', '1', 0, 0, 0,    0,    0,    0});
  s.insert(s.end(), desc.begin(), desc.end());
  // Type 5 is "vrpn_Tracker Pos_Quat" (21 characters): length 24 + 4 + 22 = 50, padded to 56.
  auto type = bytes({0, 0, 0,    50,   0,    0,    0, 0, 0, 0, 0, 0, 0, 0,
                     0, 5, 0xFF, 0xFF, 0xFF, 0xFE, 0, 0, 0, 1, 0, 0, 0, 22});
  const char* name = "vrpn_Tracker Pos_Quat";
  type.insert(type.end(), name, name + 22);
  type.resize(56, 0);
  s.insert(s.end(), type.begin(), type.end());
  // A pose of sensor 0 at t = 1700000000.25 s: position (1, -2, 0.5), quaternion (0, 0, 0, 1),
  // big-endian doubles: 1.0 = 3FF0..., -2.0 = C000..., 0.5 = 3FE0....
  auto pose = bytes({0, 0, 0, 88, 0x65, 0x53, 0xF1, 0x00, 0x00, 0x03, 0xD0, 0x90, 0, 0, 0, 3,
                     0, 0, 0, 5,  0,    0,    0,    2,    0,    0,    0,    0,    0, 0, 0, 0});
  for (int hi : {0x3F, 0xC0, 0x3F}) {
    pose.push_back(static_cast<std::uint8_t>(hi));
    pose.push_back(hi == 0x3F ? (pose.size() < 40 ? 0xF0 : 0xE0) : 0x00);
    pose.resize(pose.size() + 6, 0);
  }
  pose.resize(pose.size() + 24, 0);  // x, y, z of the quaternion: 0
  pose.push_back(0x3F);
  pose.push_back(0xF0);
  pose.resize(pose.size() + 6, 0);
  s.insert(s.end(), pose.begin(), pose.end());
  return s;
}

TEST(VrpnProtocol, ReadsAStreamWrittenByHandFromTheProtocolsDescription) {
  const auto stream = hand_written_stream();
  ASSERT_EQ(stream.size(), 24u + 40u + 56u + 88u);
  VrpnTrackerReader reader("Rigid1", 0);
  std::vector<StampedPose> poses;
  ASSERT_TRUE(reader.push(stream.data(), stream.size(), poses)) << reader.error();
  ASSERT_EQ(poses.size(), 1u);
  EXPECT_DOUBLE_EQ(poses[0].time_s, 1700000000.25);
  EXPECT_EQ(poses[0].pose.position, Vec3(1.0, -2.0, 0.5));
  EXPECT_DOUBLE_EQ(poses[0].pose.q_world_body.w(), 1.0);
}

TEST(VrpnProtocol, ReadsTheStreamInAnySplit) {
  const auto stream = hand_written_stream();
  for (std::size_t chunk : {1u, 3u, 7u, 23u, 25u, 100u}) {
    VrpnTrackerReader reader("Rigid1", 0);
    std::vector<StampedPose> poses;
    for (std::size_t i = 0; i < stream.size(); i += chunk)
      ASSERT_TRUE(reader.push(stream.data() + i, std::min(chunk, stream.size() - i), poses));
    ASSERT_EQ(poses.size(), 1u) << "chunk " << chunk;
    EXPECT_EQ(poses[0].pose.position, Vec3(1.0, -2.0, 0.5));
  }
}

TEST(VrpnProtocol, TheEncoderWritesWhatTheHandWrote) {
  auto stream = hand_written_stream();
  std::vector<std::uint8_t> mine;
  append_vrpn_message(mine, {3, kSenderDescription, 0.0, vrpn_name_payload("Rigid1")}, 0);
  append_vrpn_message(mine, {5, kTypeDescription, 0.0, vrpn_name_payload(kPosQuatType)}, 1);
  TrackerPose p;
  p.position = Vec3(1.0, -2.0, 0.5);
  append_vrpn_message(mine, {3, 5, 1700000000.25, pack_pos_quat(p)}, 2);
  EXPECT_EQ(mine, std::vector<std::uint8_t>(stream.begin() + 24, stream.end()));
  const auto cookie = vrpn_cookie();
  EXPECT_EQ(std::memcmp(cookie.data(), "vrpn: ver. 07.35  0", 19), 0);
  EXPECT_TRUE(vrpn_cookie_compatible(stream.data()));  // 07.38 talks to 07.35
}

TEST(VrpnProtocol, OnlyTheNamedTrackersSensorIsTaken) {
  const auto stream = hand_written_stream();
  for (auto [name, sensor] : {std::pair<const char*, int>{"Rigid2", 0}, {"Rigid1", 1}}) {
    VrpnTrackerReader reader(name, sensor);
    std::vector<StampedPose> poses;
    ASSERT_TRUE(reader.push(stream.data(), stream.size(), poses));
    EXPECT_TRUE(poses.empty());
    EXPECT_EQ(reader.ignored(), 1u);
  }
}

TEST(VrpnProtocol, RefusesAnotherMajorVersionAndMalformedMessages) {
  auto stream = hand_written_stream();
  {
    auto other = stream;
    other[12] = '8';  // "vrpn: ver. 08.38"
    VrpnTrackerReader reader("Rigid1", 0);
    std::vector<StampedPose> poses;
    EXPECT_FALSE(reader.push(other.data(), other.size(), poses));
    EXPECT_NE(reader.error().find("not of version 07"), std::string::npos) << reader.error();
  }
  {
    auto huge = stream;
    huge[24] = 0x7F;  // a length of about 2 GB
    VrpnTrackerReader reader("Rigid1", 0);
    std::vector<StampedPose> poses;
    EXPECT_FALSE(reader.push(huge.data(), huge.size(), poses));
    EXPECT_NE(reader.error().find("allowed: 24 to 64000"), std::string::npos) << reader.error();
  }
  {
    auto long_name = stream;
    long_name[24 + 27] = 200;  // the sender's name claims 200 bytes in a payload of 11
    VrpnTrackerReader reader("Rigid1", 0);
    std::vector<StampedPose> poses;
    EXPECT_FALSE(reader.push(long_name.data(), long_name.size(), poses));
    EXPECT_NE(reader.error().find("sender name of length 200"), std::string::npos)
        << reader.error();
  }
  {
    auto nan = stream;
    nan[24 + 40 + 56 + 32] = 0x7F;  // position x: 0x7FF0... is infinity
    VrpnTrackerReader reader("Rigid1", 0);
    std::vector<StampedPose> poses;
    EXPECT_TRUE(reader.push(nan.data(), nan.size(), poses));
    EXPECT_TRUE(poses.empty());
    EXPECT_EQ(reader.ignored(), 1u);
  }
}

}  // namespace
}  // namespace flatflight::mocap
