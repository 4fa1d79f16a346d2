#include "flatflight/core/trajectories.h"

#include <array>
#include <cmath>
#include <cstring>

#include "flatflight/core/errors.h"
#include "flatflight/core/validation.h"

namespace flatflight {
namespace {

// identity(): a name, then each parameter's bytes (bit for bit: -0 and NaN payloads too).
void append_bits(std::string& key, double x) {
  char bytes[sizeof x];
  std::memcpy(bytes, &x, sizeof x);
  key.append(bytes, sizeof x);
}
void append_bits(std::string& key, const HeadingProfile& h) {
  key += static_cast<char>(h.mode);
  for (const double x : {h.psi0_rad, h.rate_radps, h.min_speed_mps}) append_bits(key, x);
}

// k-th derivative (k = 0..4) of cos(c t) and sin(c t): c^k cos(c t + k pi/2), c^k sin(...).
// The phase shift by k pi/2 cycles (cos, -sin, -cos, sin), so one cos and one sin suffice.
std::array<double, 5> cos_derivatives(double c, double t) {
  const double co = std::cos(c * t), si = std::sin(c * t), c2 = c * c;
  return {co, -c * si, -c2 * co, c2 * c * si, c2 * c2 * co};
}

std::array<double, 5> sin_derivatives(double c, double t) {
  const double co = std::cos(c * t), si = std::sin(c * t), c2 = c * c;
  return {si, c * co, -c2 * si, -c2 * c * co, c2 * c2 * si};
}

bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }

std::string validate_heading(const HeadingProfile& h) {
  if (h.mode == HeadingProfile::Mode::kWaypoints || h.mode == HeadingProfile::Mode::kAlongPath)
    return std::string("heading '") + to_string(h.mode) +
           "' is only defined for trajectory.type=waypoints or samples";
  if (!std::isfinite(h.psi0_rad)) return "heading.psi0_rad must be finite";
  if (!std::isfinite(h.rate_radps)) return "heading.rate_radps must be finite";
  return {};
}

void apply_heading(FlatOutput& y, double psi0, double rate, double t) {
  y.psi_rad = psi0 + rate * t;
  y.psi_rate_radps = rate;
  y.psi_accel_radps2 = 0.0;
}

double heading_rate(const HeadingProfile& h, double rotating_rate) {
  switch (h.mode) {
    case HeadingProfile::Mode::kConstant:
      return 0.0;
    case HeadingProfile::Mode::kRotating:
      return rotating_rate;
    case HeadingProfile::Mode::kRate:
      return h.rate_radps;
    case HeadingProfile::Mode::kWaypoints:
    case HeadingProfile::Mode::kAlongPath:
      break;  // refused by validate_heading
  }
  return 0.0;
}

void throw_if(const std::string& message, const char* what) {
  if (!message.empty()) throw ConfigError(std::string(what) + ": " + message);
}

}  // namespace

std::span<const EnumName<HeadingProfile::Mode>> enum_names(HeadingProfile::Mode) {
  using M = HeadingProfile::Mode;
  static constexpr EnumName<M> kNames[] = {{M::kConstant, "constant"},
                                           {M::kRotating, "rotating"},
                                           {M::kRate, "rate"},
                                           {M::kWaypoints, "waypoints"},
                                           {M::kAlongPath, "along_path"}};
  return kNames;
}

const char* to_string(HeadingProfile::Mode mode) { return enum_name(mode); }

std::optional<HeadingProfile::Mode> parse_heading_mode(const std::string& name) {
  return parse_enum<HeadingProfile::Mode>(name);
}

std::string FigureEightParams::validate() const {
  if (!std::isfinite(alpha_m)) return "alpha_m must be finite";
  if (!std::isfinite(beta_m)) return "beta_m must be finite";
  if (!std::isfinite(gamma_m)) return "gamma_m must be finite";
  if (!std::isfinite(eta_m)) return "eta_m must be finite";
  if (!finite_positive(lap_s) || lap_s > 1e5)
    return rule_broken("lap_s", lap_s, "must be in (0, 1e5] s");
  return validate_heading(heading);
}

FigureEight::FigureEight(const FigureEightParams& params) : params_(params) {
  throw_if(params.validate(), "figure eight");
  omega_ = 4.0 * kPi / params.lap_s;
  heading_rate_ = heading_rate(params.heading, omega_ / 2.0);
}

FlatOutput FigureEight::sample(double t) const {
  const auto cn = cos_derivatives(omega_ / 2.0, t);
  const auto se = sin_derivatives(omega_, t);
  const double a = params_.alpha_m, b = params_.beta_m, g = params_.gamma_m;
  FlatOutput y;
  y.t_s = t;
  y.p_ned_m = {a * cn[0], b * se[0], -g * se[0] - params_.eta_m};
  y.v_ned_mps = {a * cn[1], b * se[1], -g * se[1]};
  y.a_ned_mps2 = {a * cn[2], b * se[2], -g * se[2]};
  y.j_ned_mps3 = {a * cn[3], b * se[3], -g * se[3]};
  y.s_ned_mps4 = {a * cn[4], b * se[4], -g * se[4]};
  apply_heading(y, params_.heading.psi0_rad, heading_rate_, t);
  return y;
}

std::optional<std::string> FigureEight::identity() const {
  std::string key = "figure_eight";
  for (const double x :
       {params_.alpha_m, params_.beta_m, params_.gamma_m, params_.eta_m, params_.lap_s})
    append_bits(key, x);
  append_bits(key, params_.heading);
  return key;
}

std::string CircleParams::validate() const {
  if (!center_ned_m.allFinite()) return "center_ned_m must be finite";
  if (!finite_positive(radius_m)) return "radius_m must be a finite number > 0";
  if (!finite_positive(period_s) || period_s > 1e5)
    return rule_broken("period_s", period_s, "must be in (0, 1e5] s");
  return validate_heading(heading);
}

Circle::Circle(const CircleParams& params) : params_(params) {
  throw_if(params.validate(), "circle");
  rate_ = 2.0 * kPi / params.period_s;
  heading_rate_ = heading_rate(params.heading, rate_);
}

FlatOutput Circle::sample(double t) const {
  const auto c = cos_derivatives(rate_, t);
  const auto s = sin_derivatives(rate_, t);
  const double r = params_.radius_m;
  FlatOutput y;
  y.t_s = t;
  y.p_ned_m = params_.center_ned_m + Vec3(r * c[0], r * s[0], 0.0);
  y.v_ned_mps = {r * c[1], r * s[1], 0.0};
  y.a_ned_mps2 = {r * c[2], r * s[2], 0.0};
  y.j_ned_mps3 = {r * c[3], r * s[3], 0.0};
  y.s_ned_mps4 = {r * c[4], r * s[4], 0.0};
  apply_heading(y, params_.heading.psi0_rad, heading_rate_, t);
  return y;
}

std::optional<std::string> Circle::identity() const {
  std::string key = "circle";
  for (const double x : {params_.center_ned_m.x(), params_.center_ned_m.y(),
                         params_.center_ned_m.z(), params_.radius_m, params_.period_s})
    append_bits(key, x);
  append_bits(key, params_.heading);
  return key;
}

std::string HoverParams::validate() const {
  if (!p_ned_m.allFinite()) return "p_ned_m must be finite";
  if (heading.mode == HeadingProfile::Mode::kRotating)
    return "heading 'rotating' is not defined for hover; use 'constant' or 'rate'";
  return validate_heading(heading);
}

Hover::Hover(const HoverParams& params) : params_(params) { throw_if(params.validate(), "hover"); }

FlatOutput Hover::sample(double t) const {
  FlatOutput y;
  y.t_s = t;
  y.p_ned_m = params_.p_ned_m;
  apply_heading(y, params_.heading.psi0_rad, heading_rate(params_.heading, 0.0), t);
  return y;
}

std::optional<std::string> Hover::identity() const {
  std::string key = "hover";
  for (const double x : {params_.p_ned_m.x(), params_.p_ned_m.y(), params_.p_ned_m.z()})
    append_bits(key, x);
  append_bits(key, params_.heading);
  return key;
}

}  // namespace flatflight
