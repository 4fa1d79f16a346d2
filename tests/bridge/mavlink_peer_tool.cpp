// The C++ side of the cross-check against an independent MAVLink implementation (npm
// node-mavlink, tests/bridge/peer/check_peer.mjs):
//   mavlink_peer_tool emit    writes frames of known messages to stdout (binary);
//   mavlink_peer_tool parse   parses stdin as a byte stream and prints one line per frame:
//                             "<name> v<version> seq=<n> sys=<n> comp=<n> signed=<0|1> k=v ...".
#include <cstdio>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

#include "flatflight/bridge/autopilot_dialect.h"
#include "flatflight/bridge/mavlink_frame.h"
#include "flatflight/bridge/mavlink_messages.h"

using namespace flatflight::bridge;

namespace {

void emit() {
  FrameWriter w(7, 42, 200);
  std::vector<Payload> msgs;
  Heartbeat hb;
  hb.type = 13;
  hb.autopilot = 12;
  hb.base_mode = 129;
  hb.custom_mode = 393216;
  hb.system_status = 4;
  msgs.push_back(pack(hb));
  SetAttitudeTarget st;
  st.time_boot_ms = 123456;
  st.q = {0.5f, 0.5f, -0.5f, 0.5f};
  st.body_yaw_rate_radps = 0.75f;
  st.thrust = 0.625f;
  st.type_mask = 3;
  st.thrust_body = {0.0f, 0.0f, -0.625f};
  msgs.push_back(pack(st));
  LocalPositionNed lp;
  lp.time_boot_ms = 99;
  lp.x_m = 1.5f;
  lp.y_m = -2.25f;
  lp.z_m = -3.0f;
  lp.vz_mps = 0.5f;
  msgs.push_back(pack(lp));
  Odometry od;
  od.time_usec = 1234567890123ULL;
  od.x_m = 4.0f;
  od.q = {1.0f, 0.0f, 0.0f, 0.0f};
  od.vy_mps = -1.5f;
  od.yawspeed_radps = 0.25f;
  od.quality = 77;
  msgs.push_back(pack(od));
  Timesync ts;
  ts.ts1_ns = 987654321012LL;
  ts.target_system = 1;
  msgs.push_back(pack(ts));
  AttPosMocap mo;
  mo.time_usec = 55;
  mo.q = {0.0f, 0.0f, 0.0f, 1.0f};
  mo.x_m = 0.125f;
  mo.z_m = -1.0f;
  msgs.push_back(pack(mo));
  CommandLong cl;
  cl.command = 400;
  cl.param = {1.0f, 21196.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f};
  cl.target_system = 1;
  cl.target_component = 1;
  msgs.push_back(pack(cl));
  AttitudeQuaternion aq;
  aq.time_boot_ms = 4242;
  aq.q = {0.0f, 1.0f, 0.0f, 0.0f};
  aq.rollspeed_radps = -0.5f;
  aq.yawspeed_radps = 2.0f;
  msgs.push_back(pack(aq));
  AttitudeTargetReport at;
  at.time_boot_ms = 777;
  at.q = {0.5f, -0.5f, 0.5f, 0.5f};
  at.body_pitch_rate_radps = 0.125f;
  at.thrust = 0.375f;
  at.type_mask = 128;
  msgs.push_back(pack(at));
  CommandAck ack;
  ack.command = 176;
  ack.result = 1;
  ack.target_system = 245;
  ack.target_component = 191;
  msgs.push_back(pack(ack));
  VisionSample v;  // motion capture for PX4's EKF2 and for ArduPilot
  v.time_usec = 31415926;
  v.p_ned_m = flatflight::Vec3(1.25, -0.5, -2.0);
  v.q_ned_frd = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, flatflight::Vec3::UnitZ()));
  v.position_variance_m2 = 4e-6;
  v.attitude_variance_rad2 = 1e-4;
  v.reset_counter = 3;
  msgs.push_back(vision_estimate(Autopilot::kPx4, v));
  msgs.push_back(vision_estimate(Autopilot::kArduPilot, v));
  std::vector<std::uint8_t> out(kMaxFrameBytes);
  for (const Payload& p : msgs) {
    const std::size_t n = write(w, p, out.data());
    std::fwrite(out.data(), 1, n, stdout);
  }
}

void parse() {
  const std::vector<std::uint8_t> in((std::istreambuf_iterator<char>(std::cin)),
                                     std::istreambuf_iterator<char>());
  MavlinkParser parser;
  std::vector<MavlinkFrame> frames;
  parser.push(in.data(), in.size(), frames);
  for (const MavlinkFrame& f : frames) {
    std::printf("%s v%d seq=%u sys=%u comp=%u signed=%d", message_spec(f.message_id)->name,
                f.version, f.sequence, f.system_id, f.component_id, f.is_signed ? 1 : 0);
    if (auto m = unpack<Heartbeat>(f))
      std::printf(" type=%u autopilot=%u base_mode=%u custom_mode=%u", m->type, m->autopilot,
                  m->base_mode, m->custom_mode);
    if (auto m = unpack<SetAttitudeTarget>(f))
      std::printf(" q0=%.9g q1=%.9g thrust=%.9g type_mask=%u thrust_body2=%.9g yaw_rate=%.9g",
                  m->q[0], m->q[1], m->thrust, m->type_mask, m->thrust_body[2],
                  m->body_yaw_rate_radps);
    if (auto m = unpack<LocalPositionNed>(f))
      std::printf(" x=%.9g y=%.9g z=%.9g vz=%.9g", m->x_m, m->y_m, m->z_m, m->vz_mps);
    if (auto m = unpack<Odometry>(f))
      std::printf(" time_usec=%llu x=%.9g vy=%.9g quality=%d",
                  static_cast<unsigned long long>(m->time_usec), m->x_m, m->vy_mps, m->quality);
    if (auto m = unpack<CommandAck>(f)) std::printf(" command=%u result=%u", m->command, m->result);
    std::printf("\n");
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc == 2 ? argv[1] : "";
  if (mode == "emit") {
    emit();
    return 0;
  }
  if (mode == "parse") {
    parse();
    return 0;
  }
  std::fprintf(stderr, "usage: mavlink_peer_tool emit|parse\n");
  return 2;
}
