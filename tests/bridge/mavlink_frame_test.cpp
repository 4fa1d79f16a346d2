#include "flatflight/bridge/mavlink_frame.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "flatflight/bridge/mavlink_messages.h"

namespace flatflight::bridge {
namespace {

std::vector<std::uint8_t> frame_of(FrameWriter& w, const Payload& p) {
  std::vector<std::uint8_t> b(kMaxFrameBytes);
  b.resize(write(w, p, b.data()));
  return b;
}

std::vector<MavlinkFrame> parse(const std::vector<std::uint8_t>& bytes,
                                MavlinkParser* parser = nullptr) {
  MavlinkParser local;
  std::vector<MavlinkFrame> out;
  (parser ? *parser : local).push(bytes.data(), bytes.size(), out);
  return out;
}

TEST(MavlinkFrame, EveryMessageRoundTripsItsFields) {
  FrameWriter w(42, 191);
  std::vector<std::uint8_t> all;
  Heartbeat hb;
  hb.custom_mode = 0x00060000;
  hb.type = 2;
  hb.autopilot = 12;
  hb.base_mode = 128 | 1;
  hb.system_status = 4;
  AttitudeQuaternion aq;
  aq.time_boot_ms = 123456;
  aq.q = {0.9f, 0.1f, -0.3f, 0.2f};
  aq.yawspeed_radps = -1.25f;
  LocalPositionNed lp;
  lp.time_boot_ms = 99;
  lp.x_m = 1.5f;
  lp.z_m = -2.0f;
  lp.vy_mps = 0.25f;
  CommandLong cl;
  cl.command = 400;
  cl.param = {1.0f, 21196.0f, 0, 0, 0, 0, 7.0f};
  cl.target_system = 3;
  CommandAck ack;
  ack.command = 176;
  ack.result = 4;
  ack.result_param2 = -7;
  SetAttitudeTarget st;
  st.q = {0.7f, 0.0f, 0.7f, 0.1f};
  st.thrust = 0.42f;
  st.type_mask = 0x07;
  st.thrust_body = {0.0f, 0.0f, -0.42f};
  AttitudeTargetReport at;
  at.thrust = 0.3f;
  at.type_mask = 3;
  at.body_pitch_rate_radps = 0.5f;
  Timesync ts;
  ts.tc1_ns = 0;
  ts.ts1_ns = 1234567890123LL;
  ts.target_system = 1;
  AttPosMocap mo;
  mo.time_usec = 9876543210ULL;
  mo.x_m = -0.5f;
  mo.q = {0.0f, 1.0f, 0.0f, 0.0f};
  Odometry od;
  od.time_usec = 42;
  od.vz_mps = -0.75f;
  od.quality = -1;
  od.frame_id = 20;
  for (const Payload& p : {pack(hb), pack(aq), pack(lp), pack(cl), pack(ack), pack(st), pack(at),
                           pack(ts), pack(mo), pack(od)}) {
    const auto f = frame_of(w, p);
    all.insert(all.end(), f.begin(), f.end());
  }
  const auto frames = parse(all);
  ASSERT_EQ(frames.size(), 10u);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(frames[i].sequence, i);  // one counter per writer
    EXPECT_EQ(frames[i].system_id, 42);
    EXPECT_EQ(frames[i].component_id, 191);
  }
  const auto hb2 = unpack<Heartbeat>(frames[0]);
  ASSERT_TRUE(hb2);
  EXPECT_EQ(hb2->custom_mode, hb.custom_mode);
  EXPECT_EQ(hb2->autopilot, 12);
  EXPECT_EQ(hb2->base_mode, 129);
  EXPECT_FALSE(unpack<Heartbeat>(frames[1]));  // another message
  EXPECT_EQ(unpack<AttitudeQuaternion>(frames[1])->q, aq.q);
  EXPECT_EQ(unpack<AttitudeQuaternion>(frames[1])->yawspeed_radps, -1.25f);
  EXPECT_EQ(unpack<LocalPositionNed>(frames[2])->z_m, -2.0f);
  EXPECT_EQ(unpack<CommandLong>(frames[3])->param, cl.param);
  EXPECT_EQ(unpack<CommandLong>(frames[3])->command, 400);
  EXPECT_EQ(unpack<CommandAck>(frames[4])->result_param2, -7);
  const auto st2 = unpack<SetAttitudeTarget>(frames[5]);
  EXPECT_EQ(frames[5].length, 51);  // the thrust_body extension is on the wire
  EXPECT_EQ(st2->thrust_body, st.thrust_body);
  EXPECT_EQ(st2->type_mask, 0x07);
  EXPECT_EQ(unpack<AttitudeTargetReport>(frames[6])->body_pitch_rate_radps, 0.5f);
  EXPECT_EQ(unpack<Timesync>(frames[7])->ts1_ns, ts.ts1_ns);
  EXPECT_EQ(unpack<AttPosMocap>(frames[8])->time_usec, mo.time_usec);
  EXPECT_EQ(unpack<AttPosMocap>(frames[8])->q, mo.q);
  EXPECT_TRUE(std::isnan(frames[8].payload[36 + 3] == 0x7F ? NAN : 0.0));  // covariance NaN
  EXPECT_EQ(unpack<Odometry>(frames[9])->quality, -1);
  EXPECT_EQ(unpack<Odometry>(frames[9])->vz_mps, -0.75f);
}

TEST(MavlinkFrame, AStreamWithGarbageAndFramesSplitAnywhereGivesTheSameFrames) {
  FrameWriter w(1, 1);
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> byte(0, 255);
  std::vector<std::uint8_t> stream;
  int sent = 0;
  for (int i = 0; i < 50; ++i) {
    for (int g = 0; g < i % 7; ++g) stream.push_back(static_cast<std::uint8_t>(byte(rng)));
    if (i % 5 == 0) stream.push_back(0xFD);  // a false start byte
    LocalPositionNed lp;
    lp.time_boot_ms = static_cast<std::uint32_t>(i);
    const auto f = frame_of(w, pack(lp));
    stream.insert(stream.end(), f.begin(), f.end());
    ++sent;
  }
  // All at once, and one byte at a time.
  const auto whole = parse(stream);
  MavlinkParser p;
  std::vector<MavlinkFrame> bytewise;
  for (std::uint8_t b : stream) p.push(&b, 1, bytewise);
  ASSERT_EQ(whole.size(), static_cast<std::size_t>(sent));
  ASSERT_EQ(bytewise.size(), whole.size());
  for (std::size_t i = 0; i < whole.size(); ++i) {
    EXPECT_EQ(unpack<LocalPositionNed>(whole[i])->time_boot_ms, i);
    EXPECT_EQ(unpack<LocalPositionNed>(bytewise[i])->time_boot_ms, i);
  }
  EXPECT_GT(p.stats().skipped_bytes, 0u);
}

// Recomputes a hand-edited v2 frame's checksum.
void reseal(std::vector<std::uint8_t>& f, std::uint8_t crc_extra) {
  const std::size_t len = f[1];
  std::uint16_t crc = crc16_mcrf4xx(f.data() + 1, 9 + len);
  crc = crc16_mcrf4xx(&crc_extra, 1, crc);
  f[10 + len] = static_cast<std::uint8_t>(crc & 0xFF);
  f[11 + len] = static_cast<std::uint8_t>(crc >> 8);
}

TEST(MavlinkFrame, SignedFramesMavlink1AndEmptyPayloadsAreValid) {
  FrameWriter w(1, 1);
  Heartbeat hb;
  hb.type = 13;
  // Signed: incompat flag 0x01 and 13 signature bytes after the checksum.
  auto s = frame_of(w, pack(hb));
  s[2] = 0x01;
  reseal(s, 50);
  for (int i = 0; i < 13; ++i) s.push_back(static_cast<std::uint8_t>(0xA0 + i));
  auto frames = parse(s);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_TRUE(frames[0].is_signed);
  EXPECT_EQ(unpack<Heartbeat>(frames[0])->type, 13);
  // MAVLink 1: 0xFE, len, seq, sys, comp, id, payload, checksum.
  const Payload p = pack(hb);
  std::vector<std::uint8_t> v1 = {0xFE, 9, 5, 7, 8, 0};
  v1.insert(v1.end(), p.bytes.begin(), p.bytes.begin() + 9);
  std::uint16_t crc = crc16_mcrf4xx(v1.data() + 1, 5 + 9);
  const std::uint8_t extra = 50;
  crc = crc16_mcrf4xx(&extra, 1, crc);
  v1.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  v1.push_back(static_cast<std::uint8_t>(crc >> 8));
  frames = parse(v1);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].version, 1);
  EXPECT_EQ(frames[0].system_id, 7);
  EXPECT_EQ(unpack<Heartbeat>(frames[0])->type, 13);
  // A v2 frame with len 0 (an all-zero payload truncated to nothing): every field zero.
  std::vector<std::uint8_t> empty = {0xFD, 0, 0, 0, 0, 1, 1, 111, 0, 0, 0, 0};
  reseal(empty, 34);
  frames = parse(empty);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(unpack<Timesync>(frames[0])->ts1_ns, 0);
}

TEST(MavlinkFrame, AnAllZeroPayloadIsWrittenWithItsFirstByte) {
  // MAVLink 2 drops a payload's trailing zeros but never its first byte: an all-zero TIMESYNC
  // goes out with length 1 (13 bytes on the wire), one with a last nonzero byte whole.
  FrameWriter w(1, 1);
  std::uint8_t buf[kMaxFrameBytes];
  const std::size_t n = write(w, pack(Timesync{}), buf);
  EXPECT_EQ(buf[0], 0xFD);
  EXPECT_EQ(buf[1], 1);
  EXPECT_EQ(buf[10], 0);
  EXPECT_EQ(n, 13u);
  Timesync last;
  last.target_component = 9;  // the last field of its extensions
  write(w, pack(last), buf);
  EXPECT_EQ(buf[1], message_spec(Timesync::kId)->max_length);
}

TEST(MavlinkFrame, ACorruptedByteLosesOnlyItsFrameAndUnknownMessagesAreSkipped) {
  FrameWriter w(1, 1);
  Heartbeat hb;
  auto a = frame_of(w, pack(hb));
  auto b = frame_of(w, pack(hb));
  a[12] ^= 0x10;  // corrupt the first frame's payload
  // An unknown message (id 9999) with 20 payload bytes: skipped.
  std::vector<std::uint8_t> unknown = {0xFD, 20, 0, 0, 0, 1, 1, 0x0F, 0x27, 0};
  for (int i = 0; i < 22; ++i) unknown.push_back(static_cast<std::uint8_t>(3 * i + 1));
  std::vector<std::uint8_t> stream = a;
  stream.insert(stream.end(), unknown.begin(), unknown.end());
  stream.insert(stream.end(), b.begin(), b.end());
  MavlinkParser p;
  const auto frames = parse(stream, &p);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].sequence, 1);
  EXPECT_EQ(p.stats().bad_checksum, 1u);
  EXPECT_GE(p.stats().unknown_message, 1u);
}

// Finding 9 of issue 21: start bytes inside messages the parser does not know (PX4 streams
// dozens) were counted as corrupted frames (25 in 5 s against PX4).
TEST(MavlinkFrame, StartBytesInsideUnknownMessagesAreFalseStartsNotCorruption) {
  FrameWriter w(1, 1);
  Heartbeat hb;
  // An unknown message (id 105, HIGHRES_IMU's) whose payload holds what looks like the start
  // of a HEARTBEAT frame (0xFD, len 9, id 0) with a checksum that cannot match.
  std::vector<std::uint8_t> unknown = {0xFD, 30, 0, 0, 0, 1, 1, 105, 0, 0};
  const std::vector<std::uint8_t> fake = {0xFD, 9, 0, 0, 0, 1, 1, 0, 0, 0};
  unknown.insert(unknown.end(), fake.begin(), fake.end());
  for (int i = 0; i < 22; ++i) unknown.push_back(static_cast<std::uint8_t>(7 * i + 2));
  std::vector<std::uint8_t> stream;
  for (int k = 0; k < 5; ++k) {
    const auto f = frame_of(w, pack(hb));
    stream.insert(stream.end(), f.begin(), f.end());
    stream.insert(stream.end(), unknown.begin(), unknown.end());
  }
  MavlinkParser p;
  const auto frames = parse(stream, &p);
  EXPECT_EQ(frames.size(), 5u);
  EXPECT_EQ(p.stats().bad_checksum, 0u);
  EXPECT_EQ(p.stats().unknown_message, 5u);
  EXPECT_GE(p.stats().false_starts, 5u);
}

TEST(MavlinkFrame, SequenceNumbersWrapAndTheWaitingBufferStaysSmall) {
  FrameWriter w(1, 1, 254);
  Heartbeat hb;
  std::vector<std::uint8_t> s;
  for (int i = 0; i < 3; ++i) {
    const auto f = frame_of(w, pack(hb));
    s.insert(s.end(), f.begin(), f.end());
  }
  const auto frames = parse(s);
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[0].sequence, 254);
  EXPECT_EQ(frames[2].sequence, 0);
  // A megabyte of noise: nothing comes out, every byte is accounted for as skipped or as a
  // rejected candidate, and the parser keeps at most one frame's worth waiting.
  MavlinkParser p;
  std::vector<MavlinkFrame> out;
  std::mt19937_64 rng(5);
  std::vector<std::uint8_t> noise(1 << 20);
  for (auto& x : noise) x = static_cast<std::uint8_t>(rng());
  p.push(noise.data(), noise.size(), out);
  EXPECT_TRUE(out.empty() || out.size() < 3);  // a random 16-bit checksum can match, rarely
  EXPECT_GE(p.stats().skipped_bytes, noise.size() - kMaxFrameBytes);
}

}  // namespace
}  // namespace flatflight::bridge
