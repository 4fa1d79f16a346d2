#include "flatflight/core/command.h"

namespace flatflight {

const char* to_string(CommandMode m) {
  switch (m) {
    case CommandMode::kAttitudeYawRate:
      return "attitude_yaw_rate";
    case CommandMode::kAttitudeRates:
      return "attitude_rates";
    case CommandMode::kRates:
      return "rates";
  }
  return "?";
}

std::optional<CommandMode> parse_command_mode(const std::string& s) {
  for (CommandMode m :
       {CommandMode::kAttitudeYawRate, CommandMode::kAttitudeRates, CommandMode::kRates})
    if (s == to_string(m)) return m;
  return std::nullopt;
}

}  // namespace flatflight
