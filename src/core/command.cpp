#include "flatflight/core/command.h"

namespace flatflight {

std::span<const EnumName<CommandMode>> enum_names(CommandMode) {
  static constexpr EnumName<CommandMode> kNames[] = {
      {CommandMode::kAttitudeYawRate, "attitude_yaw_rate"},
      {CommandMode::kAttitudeRates, "attitude_rates"},
      {CommandMode::kRates, "rates"}};
  return kNames;
}

const char* to_string(CommandMode m) { return enum_name(m); }

std::optional<CommandMode> parse_command_mode(const std::string& s) {
  return parse_enum<CommandMode>(s);
}

}  // namespace flatflight
