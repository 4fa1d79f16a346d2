// libFuzzer target for the simulated autopilot's command handling, with PX4's or ArduPilot's
// semantics (the input's first byte): the rest is a sequence of operations (each a byte choosing
// it, then its bytes): a COMMAND_LONG of any command and any float parameters (NaN, inf, huge), a
// SET_ATTITUDE_TARGET of any floats and type mask, a TIMESYNC of any times, a raw frame of any
// message the autopilot reads with any payload, or some ticks of flight (at most 200 per input).
// Nothing may crash or reach undefined behaviour (the sanitizers), every reply is a message the
// autopilot sends, and its telemetry stays finite.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "flatflight/bridge/mavlink_frame.h"
#include "flatflight/bridge/mavlink_messages.h"
#include "flatflight/core/errors.h"
#include "flatflight/io/config.h"
#include "flatflight/sitl/simulated_autopilot.h"

namespace {

using namespace flatflight;

// The input read from the front; zeros once it is used up.
struct Bytes {
  const std::uint8_t* data;
  std::size_t size;
  std::uint8_t byte() {
    if (size == 0) return 0;
    --size;
    return *data++;
  }
  template <class T>
  T raw() {
    std::uint8_t b[sizeof(T)];
    for (auto& x : b) x = byte();
    T v;
    std::memcpy(&v, b, sizeof(T));
    return v;
  }
};

bridge::MavlinkFrame frame_of(const bridge::Payload& p) {
  bridge::MavlinkFrame f;
  f.system_id = 255;
  f.component_id = 190;
  f.message_id = p.message_id;
  f.length = static_cast<std::uint8_t>(p.length);
  std::memcpy(f.payload.data(), p.bytes.data(), p.length);
  return f;
}

void check_replies(const std::vector<bridge::Payload>& out) {
  for (const bridge::Payload& p : out) {
    const bridge::MavlinkFrame f = frame_of(p);
    if (bridge::message_spec(p.message_id) == nullptr) std::abort();
    if (auto a = bridge::unpack<bridge::Attitude>(f))
      if (!std::isfinite(a->roll_rad) || !std::isfinite(a->pitch_rad) ||
          !std::isfinite(a->yaw_rad) || !std::isfinite(a->yawspeed_radps))
        std::abort();
    if (auto l = bridge::unpack<bridge::LocalPositionNed>(f))
      if (!std::isfinite(l->x_m) || !std::isfinite(l->z_m) || !std::isfinite(l->vz_mps))
        std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // A short session: the autopilot checks its whole flight's feasibility when it starts.
  static const io::Config c = io::parse_config("", {"simulation.duration_s=2"});
  Bytes in{data, size};
  // The first byte: PX4's or ArduPilot's semantics, ArduPilot's GUID_OPTIONS bit 3, the vision
  // fused (EKF2_EV_CTRL's position bits).
  const std::uint8_t setup = in.byte();
  sitl::SitlParams params = setup & 1 ? sitl::SitlParams::ardupilot() : sitl::SitlParams{};
  params.guid_options = setup & 1 ? setup & 8u : 0u;
  params.ev_ctrl = (setup >> 1) & 3u;
  sitl::SimulatedAutopilot ap(c.vehicle, c.scenario, c.simulation, params);
  std::vector<bridge::Payload> out;
  int ticks = 0;
  static const std::uint32_t kRead[] = {0, 11, 76, 82, 102, 111, 138, 331};
  while (in.size > 0 && ticks < 200) {  // 0.8 s of flight: some thousand inputs a second
    out.clear();
    switch (in.byte() % 5) {
      case 0: {
        bridge::CommandLong m;
        m.command = in.byte() % 2 ? in.raw<std::uint16_t>()
                                  : static_cast<std::uint16_t>(std::array<int, 6>{
                                        400, 176, 511, 512, 21, 246}[in.byte() % 6]);
        for (float& p : m.param)
          p = in.byte() % 2 ? in.raw<float>() : static_cast<float>(in.byte());
        m.target_system = in.byte() % 8 ? 1 : in.byte();
        ap.on_frame(frame_of(bridge::pack(m)), out);
        break;
      }
      case 1: {
        bridge::SetAttitudeTarget m;
        for (float& q : m.q) q = in.raw<float>();
        m.body_roll_rate_radps = in.raw<float>();
        m.body_yaw_rate_radps = in.raw<float>();
        m.thrust = in.byte() % 2 ? in.raw<float>() : in.byte() / 255.0f;
        m.type_mask = in.byte();
        ap.on_frame(frame_of(bridge::pack(m)), out);
        break;
      }
      case 2: {
        bridge::Timesync m;
        m.tc1_ns = in.byte() % 2 ? in.raw<std::int64_t>() : 0;
        m.ts1_ns = in.raw<std::int64_t>();
        ap.on_frame(frame_of(bridge::pack(m)), out);
        break;
      }
      case 3: {
        bridge::MavlinkFrame f;
        f.message_id = kRead[in.byte() % 8];
        // At most the message's length, as the parser delivers frames.
        const bridge::MessageSpec* spec = bridge::message_spec(f.message_id);
        f.length = static_cast<std::uint8_t>(in.byte() % (1 + (spec ? spec->max_length : 0)));
        for (std::size_t i = 0; i < f.length && i < f.payload.size(); ++i) f.payload[i] = in.byte();
        ap.on_frame(f, out);
        break;
      }
      default: {
        const int n = 1 + in.byte() % 16;
        for (int i = 0; i < n; ++i, ++ticks) ap.step(out);
      }
    }
    check_replies(out);
  }
  if (!std::isfinite(ap.t_s())) std::abort();
  return 0;
}
