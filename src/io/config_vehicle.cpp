// The vehicle section: its field list (config_fields.h) and the rules between its keys.

#include <fmt/format.h>

#include "config_sections.h"
#include "config_visitors.h"
#include "embedded_files.h"
#include "flatflight/io/vehicle_presets.h"
#include "flatflight/sim/vehicle_presets.h"

namespace flatflight::io {

void FieldReader::field(const char* k, std::vector<sim::Rotor>& rotors, const char*) {
  if (!s_.has(k)) return;
  const YAML::Node list = s_.raw(k);
  if (!list.IsSequence())
    fail(s_.key(k), scalar_text(list), "must be a list of {position_b_m, spin}");
  rotors.clear();
  for (std::size_t i = 0; i < list.size(); ++i) {
    Section r(list[i], s_.key(k) + "[" + std::to_string(i) + "]");
    sim::Rotor rotor;
    double spin = 1.0;
    r.vec3("position_b_m", rotor.position_b_m);
    r.number("spin", spin);
    if (spin != 1.0 && spin != -1.0) fail(r.key("spin"), std::to_string(spin), "must be 1 or -1");
    rotor.spin = static_cast<int>(spin);
    r.finish();
    rotors.push_back(rotor);
  }
}

void FieldWriter::field(const char* k, const std::vector<sim::Rotor>& rotors, const char*) {
  e_ << YAML::Key << k << YAML::Value << YAML::BeginSeq;
  for (const auto& r : rotors) {
    e_ << YAML::Flow << YAML::BeginMap;
    field("position_b_m", r.position_b_m, "");
    field("spin", r.spin, "");
    e_ << YAML::EndMap;
  }
  e_ << YAML::EndSeq;
}

namespace {

// A vehicle section's rules over v: `airframe` and `arm_length_m` lay out the rotors (the
// airframe defaulting to `airframe`, the arm to the longest of v's), then the field list, then
// `max_thrust_N` (a datasheet's thrust at the top speed) gives kf at the final top speed, then
// the point-mass inertia (sim/vehicle_presets.h) when the mass or the rotors changed without
// the inertia.
void apply_vehicle_section(Section& s, sim::VehicleModel& v, std::string& airframe) {
  const bool reshaped =
      s.has("mass_kg") || s.has("airframe") || s.has("arm_length_m") || s.has("rotors");
  const bool inertia_given =
      s.has("Jx_kgm2") || s.has("Jy_kgm2") || s.has("Jz_kgm2") || s.has("Jxz_kgm2");
  if (s.has("airframe") || s.has("arm_length_m")) {
    double arm = 0.0;
    for (const auto& r : v.airframe.rotors) arm = std::max(arm, r.position_b_m.head<2>().norm());
    s.text("airframe", airframe);
    s.number("arm_length_m", arm);
    v.airframe.rotors = sim::rotor_layout(airframe, arm);
  }
  double tilt_deg = v.max_tilt_rad / kDegToRad;
  s.number("max_tilt_deg", tilt_deg);
  if (!(tilt_deg > 0.0 && tilt_deg < 90.0))
    fail(s.key("max_tilt_deg"), std::to_string(tilt_deg), "must be in (0, 90)");
  FieldReader r(s);
  visit_fields(r, v);
  if (s.has("max_thrust_N")) {
    if (s.has("kf_N_per_radps2"))
      fail(s.key("max_thrust_N"), scalar_text(s.raw("max_thrust_N")),
           "give it or " + s.key("kf_N_per_radps2") + ", not both");
    double thrust_N = 0.0;
    s.number("max_thrust_N", thrust_N);
    if (!(thrust_N > 0.0))
      fail(s.key("max_thrust_N"), scalar_text(s.raw("max_thrust_N")), "must be > 0 N");
    const double w = v.airframe.max_speed_radps;
    const double kf = thrust_N / (w * w);
    if (w > 0.0 && !(kf >= 1e-12 && kf <= 1.0))  // (w <= 0: validate() names max_speed_radps)
      fail(s.key("max_thrust_N"), scalar_text(s.raw("max_thrust_N")),
           fmt::format("gives kf_N_per_radps2 = {:.4g} at max_speed_radps = {:.4g}: it must be "
                       "in [1e-12, 1]",
                       kf, w));
    if (w > 0.0) v.airframe.kf_N_per_radps2 = kf;
  }
  s.finish();
  if (reshaped && !inertia_given && v.body.mass_kg > 0.0 && v.airframe.validate().empty())
    sim::set_point_mass_inertia(v.body, v.airframe.rotors);
}

struct Preset {
  std::string name;
  sim::VehicleModel vehicle;
  std::string airframe;  ///< the airframe its file names (the default of arm_length_m alone)
};

// Every preset file read once (thread-safe: a campaign's threads parse at once).
const std::vector<Preset>& presets() {
  static const std::vector<Preset> all = [] {
    std::vector<Preset> out;
    for (const EmbeddedFile& f : vehicle_preset_files()) {
      Preset p{f.name, {}, "quad_x"};
      const YAML::Node root = YAML::Load(f.text);
      Section file(root, "");
      Section s = file.sub("vehicle");
      p.vehicle.preset = p.name;
      apply_vehicle_section(s, p.vehicle, p.airframe);
      file.finish();
      check(p.vehicle.validate(), "vehicle preset " + p.name + ": ");
      out.push_back(std::move(p));
    }
    return out;
  }();
  return all;
}

// The preset and the airframe its file names.
sim::VehicleModel read_preset(const std::string& name, std::string& airframe) {
  for (const Preset& p : presets())
    if (p.name == name) {
      airframe = p.airframe;
      return p.vehicle;
    }
  fail("vehicle.preset", name, "use one of " + vehicle_preset_names());
}

}  // namespace

sim::VehicleModel vehicle_preset(const std::string& name) {
  std::string airframe;
  return read_preset(name, airframe);
}

std::string vehicle_preset_names() {
  std::string names;
  for (const EmbeddedFile& f : vehicle_preset_files())
    names += (names.empty() ? "" : ", ") + std::string(f.name);
  return names;
}

void parse_vehicle(Section s, sim::VehicleModel& v) {
  // A preset first; every other key overrides it.
  std::string preset = v.preset;
  s.text("preset", preset);
  std::string airframe;
  v = read_preset(preset, airframe);
  apply_vehicle_section(s, v, airframe);
  check(v.validate(), "vehicle.");
}

}  // namespace flatflight::io
