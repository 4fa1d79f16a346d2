#pragma once
// Flies a campaign's flights on a pool of threads (the embedded engine), summary only (no log
// is kept: sim::FlightSession's accumulated statistics, the same numbers as the flight's
// summary.json). Flight j of the job list is flight j / controllers of the campaign with
// controller j % controllers; results come back in job order whatever the thread count.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "flatflight/campaign/campaign_spec.h"
#include "flatflight/core/flight_log.h"
#include "flatflight/flight/flight_config.h"

namespace flatflight::campaign {

struct FlightRecord {
  std::size_t flight = 0;
  std::string controller;
  /// kExceeded: flown to the end, its largest 3-D error beyond the campaign's
  /// failure.max_error_m. Every status but kOk is a failure.
  enum class Status { kOk, kDiverged, kInfeasible, kInvalid, kExceeded };
  Status status = Status::kOk;
  int attempts = 1;             ///< draws made (a refused configuration is drawn again)
  Draw draw;                    ///< the values flown
  FlightSummary summary;        ///< zero for an invalid or infeasible flight
  double diverged_at_s = -1.0;  ///< when it diverged; -1: it did not
  std::string message;          ///< why it diverged, was infeasible or invalid
  bool failed() const { return status != Status::kOk; }
};
const char* to_string(FlightRecord::Status s);

struct RunOptions {
  unsigned threads = 0;  ///< 0: every core
  /// Called now and then from the calling thread with (done, total) jobs.
  std::function<void(std::size_t, std::size_t)> progress;
};

/// The configuration of one job (flight, controller index), as flown: drawn until allowed.
/// attempts and the message of the last refusal are set; the config is empty-valued when no
/// attempt was allowed.
struct FlightConfig {
  io::Config config;
  Draw draw;
  int attempts = 0;
  bool valid = false;
  std::string message;
};
FlightConfig flight_config(const CampaignSpec& spec, std::size_t flight, std::size_t controller);
/// The same from the base parsed once (spec.base_yaml; what the batch runner's threads do).
FlightConfig flight_config(const CampaignSpec& spec, const flight::ConfigTemplate& base,
                           std::size_t flight, std::size_t controller);

/// Flies jobs [first, last) of the campaign (job = flight * controllers + controller).
std::vector<FlightRecord> run_jobs(const CampaignSpec& spec, std::size_t first, std::size_t last,
                                   const RunOptions& options = {});

/// One job, on the calling thread.
FlightRecord run_job(const CampaignSpec& spec, std::size_t job);
FlightRecord run_job(const CampaignSpec& spec, const flight::ConfigTemplate& base, std::size_t job);

}  // namespace flatflight::campaign
