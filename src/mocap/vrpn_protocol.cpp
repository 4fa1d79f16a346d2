#include "flatflight/mocap/vrpn_protocol.h"

#include <bit>
#include <cmath>
#include <cstring>

#include "flatflight/core/assert.h"

namespace flatflight::mocap {
namespace {

constexpr char kMagic[] = "vrpn: ver. 07.35";
constexpr std::size_t kMagicBytes = 16;
constexpr std::size_t kMajorPrefix = 14;  // "vrpn: ver. 07." : the part a peer must share

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<std::uint8_t>(v >> shift));
}
void put_f64(std::vector<std::uint8_t>& out, double d) {
  const auto v = std::bit_cast<std::uint64_t>(d);
  for (int shift = 56; shift >= 0; shift -= 8) out.push_back(static_cast<std::uint8_t>(v >> shift));
}
std::uint32_t get_u32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}
double get_f64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v = (v << 8) | p[i];
  return std::bit_cast<double>(v);
}
std::size_t padded(std::size_t n) { return (n + 7) / 8 * 8; }

}  // namespace

std::array<std::uint8_t, kCookieBytes> vrpn_cookie() {
  std::array<std::uint8_t, kCookieBytes> c{};
  std::memcpy(c.data(), kMagic, kMagicBytes);
  c[16] = ' ';
  c[17] = ' ';
  c[18] = '0';
  return c;
}

bool vrpn_name_allowed(const std::string& name) {
  if (name.empty() || name.size() >= kMaxNameBytes) return false;
  for (char c : name)
    if (c <= ' ' || c > '~' || c == '@') return false;
  return true;
}

bool vrpn_cookie_compatible(const std::uint8_t* cookie) {
  return std::memcmp(cookie, kMagic, kMajorPrefix) == 0;
}

void append_vrpn_message(std::vector<std::uint8_t>& out, const VrpnMessage& m,
                         std::uint32_t sequence) {
  FF_DEMAND(kHeaderBytes + m.payload.size() <= kMaxMessageBytes);
  const double whole = std::floor(m.time_s);
  auto usec = static_cast<std::uint32_t>(std::lround((m.time_s - whole) * 1e6));
  auto sec = static_cast<std::uint32_t>(static_cast<std::int64_t>(whole));
  if (usec >= 1000000u) usec -= 1000000u, ++sec;
  put_u32(out, static_cast<std::uint32_t>(kHeaderBytes + m.payload.size()));
  put_u32(out, sec);
  put_u32(out, usec);
  put_u32(out, static_cast<std::uint32_t>(m.sender));
  put_u32(out, static_cast<std::uint32_t>(m.type));
  put_u32(out, sequence);
  out.insert(out.end(), m.payload.begin(), m.payload.end());
  out.resize(out.size() + padded(m.payload.size()) - m.payload.size(), 0);
}

std::vector<std::uint8_t> vrpn_name_payload(const std::string& name) {
  FF_DEMAND(name.size() < kMaxNameBytes);
  std::vector<std::uint8_t> p;
  put_u32(p, static_cast<std::uint32_t>(name.size() + 1));
  p.insert(p.end(), name.begin(), name.end());
  p.push_back(0);
  return p;
}

std::vector<std::uint8_t> pack_pos_quat(const TrackerPose& pose) {
  std::vector<std::uint8_t> p;
  put_u32(p, static_cast<std::uint32_t>(pose.sensor));
  put_u32(p, static_cast<std::uint32_t>(pose.sensor));  // VRPN's padding repeats the sensor
  for (int i = 0; i < 3; ++i) put_f64(p, pose.position(i));
  const Eigen::Quaterniond& q = pose.q_world_body;
  put_f64(p, q.x());
  put_f64(p, q.y());
  put_f64(p, q.z());
  put_f64(p, q.w());
  return p;
}

std::optional<TrackerPose> unpack_pos_quat(const std::vector<std::uint8_t>& payload) {
  if (payload.size() != 64) return std::nullopt;
  TrackerPose pose;
  pose.sensor = static_cast<std::int32_t>(get_u32(payload.data()));
  for (int i = 0; i < 3; ++i) pose.position(i) = get_f64(payload.data() + 8 + 8 * i);
  const double x = get_f64(payload.data() + 32), y = get_f64(payload.data() + 40),
               z = get_f64(payload.data() + 48), w = get_f64(payload.data() + 56);
  const double norm = std::sqrt(x * x + y * y + z * z + w * w);
  if (!pose.position.allFinite() || !std::isfinite(norm) || norm < 0.5 || norm > 2.0)
    return std::nullopt;
  pose.q_world_body = Eigen::Quaterniond(w / norm, x / norm, y / norm, z / norm);
  return pose;
}

void VrpnStreamDecoder::fail(std::string why) {
  if (error_.empty()) error_ = std::move(why);
}

bool VrpnStreamDecoder::push(const std::uint8_t* data, std::size_t n) {
  if (failed()) return false;
  // What is already decoded is dropped before the buffer grows: it holds at most one message.
  if (read_ > 0) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(read_));
    read_ = 0;
  }
  buffer_.insert(buffer_.end(), data, data + n);
  if (!cookie_done_ && buffer_.size() >= kCookieBytes) {
    if (!vrpn_cookie_compatible(buffer_.data())) {
      std::string got;
      for (std::size_t i = 0; i < kMagicBytes; ++i)
        got += (buffer_[i] >= 32 && buffer_[i] < 127) ? static_cast<char>(buffer_[i]) : '?';
      fail("the peer's VRPN cookie '" + got + "' is not of version 07 (expected '" + kMagic +
           "' up to its minor version)");
      return false;
    }
    cookie_done_ = true;
    read_ = kCookieBytes;
  }
  return true;
}

std::optional<VrpnMessage> VrpnStreamDecoder::next() {
  if (failed() || !cookie_done_) return std::nullopt;
  const std::size_t left = buffer_.size() - read_;
  if (left < kHeaderBytes) return std::nullopt;
  const std::uint8_t* h = buffer_.data() + read_;
  const std::uint32_t length = get_u32(h);
  if (length < kHeaderBytes || length > kMaxMessageBytes) {
    fail("a VRPN message of " + std::to_string(length) + " bytes (allowed: " +
         std::to_string(kHeaderBytes) + " to " + std::to_string(kMaxMessageBytes) + ")");
    return std::nullopt;
  }
  const std::size_t payload_bytes = length - kHeaderBytes;
  if (left < kHeaderBytes + padded(payload_bytes)) return std::nullopt;
  VrpnMessage m;
  const std::uint32_t usec = get_u32(h + 8);
  if (usec >= 1000000u) {
    fail("a VRPN message's time has " + std::to_string(usec) + " microseconds (allowed: < 1e6)");
    return std::nullopt;
  }
  m.time_s = static_cast<double>(get_u32(h + 4)) + 1e-6 * usec;
  m.sender = static_cast<std::int32_t>(get_u32(h + 12));
  m.type = static_cast<std::int32_t>(get_u32(h + 16));
  m.payload.assign(h + kHeaderBytes, h + kHeaderBytes + payload_bytes);
  read_ += kHeaderBytes + padded(payload_bytes);
  if (m.type == kSenderDescription || m.type == kTypeDescription) {
    const char* what = m.type == kSenderDescription ? "sender" : "type";
    if (m.payload.size() < 5) {
      fail(std::string("a VRPN ") + what + " description of " + std::to_string(m.payload.size()) +
           " bytes (allowed: a length and a name)");
      return std::nullopt;
    }
    const std::uint32_t len = get_u32(m.payload.data());
    if (len < 1 || len > kMaxNameBytes || len + 4 > m.payload.size() || m.payload[3 + len] != 0) {
      fail(std::string("a VRPN ") + what + " name of length " + std::to_string(len) +
           " in a payload of " + std::to_string(m.payload.size()) + " bytes (allowed: 1 to " +
           std::to_string(kMaxNameBytes) + ", zero-terminated, within the payload)");
      return std::nullopt;
    }
    if (m.sender < 0 || static_cast<std::size_t>(m.sender) >= kMaxIds) {
      fail(std::string("a VRPN ") + what + " id " + std::to_string(m.sender) + " (allowed: 0 to " +
           std::to_string(kMaxIds - 1) + ")");
      return std::nullopt;
    }
    std::string name(reinterpret_cast<const char*>(m.payload.data()) + 4, len - 1);
    if (name.find('\0') != std::string::npos) {
      fail(std::string("a VRPN ") + what + " name with a zero inside");
      return std::nullopt;
    }
    (m.type == kSenderDescription ? senders_ : types_)[m.sender] = std::move(name);
  }
  return m;
}

std::string VrpnStreamDecoder::sender_name(std::int32_t id) const {
  auto it = senders_.find(id);
  return it == senders_.end() ? std::string() : it->second;
}
std::string VrpnStreamDecoder::type_name(std::int32_t id) const {
  auto it = types_.find(id);
  return it == types_.end() ? std::string() : it->second;
}

bool VrpnTrackerReader::push(const std::uint8_t* data, std::size_t n,
                             std::vector<StampedPose>& out) {
  if (!decoder_.push(data, n)) return false;
  while (auto m = decoder_.next()) {
    if (m->type < 0 || decoder_.type_name(m->type) != kPosQuatType) continue;
    auto pose = unpack_pos_quat(m->payload);
    if (!pose || decoder_.sender_name(m->sender) != tracker_ || pose->sensor != sensor_) {
      ++ignored_;
      continue;
    }
    ++poses_;
    out.push_back({m->time_s, *pose});
  }
  return !decoder_.failed();
}

}  // namespace flatflight::mocap
