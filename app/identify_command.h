#pragma once
// `flatflight identify LOG.csv`: the drag, thrust scale and lags fitted from a flight log
// (identification/aerodynamics_fit.h), printed with the configuration keys that use them.

#include <optional>
#include <string>

namespace flatflight::app {

struct IdentifyOptions {
  std::string log;                    ///< the CSV (flatflight's log.csv columns)
  std::optional<std::string> config;  ///< the run's config.yaml: the believed mass from it
  std::optional<double> mass_kg;      ///< or the believed mass directly
  /// log is the prefix of a PX4 log's topics exported by ulog2csv (io/px4_topics.h); the
  /// largest thrust and the thrust curve from --config, or --max-thrust-N (linear curve).
  bool px4 = false;
  std::optional<double> max_thrust_N;
};

int run_identify(const IdentifyOptions& o);

}  // namespace flatflight::app
