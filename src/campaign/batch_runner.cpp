#include "flatflight/campaign/batch_runner.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "flatflight/core/assert.h"
#include "flatflight/core/cancellation.h"
#include "flatflight/core/errors.h"
#include "flatflight/flight/flight_config.h"
#include "flatflight/flight/flight_setup.h"
#include "flatflight/sim/lockstep_flights.h"

namespace flatflight::campaign {

const char* to_string(FlightRecord::Status s) {
  switch (s) {
    case FlightRecord::Status::kOk:
      return "ok";
    case FlightRecord::Status::kDiverged:
      return "diverged";
    case FlightRecord::Status::kInfeasible:
      return "infeasible";
    case FlightRecord::Status::kExceeded:
      return "exceeded";
    case FlightRecord::Status::kInvalid:
      break;
  }
  return "invalid";
}

FlightConfig flight_config(const CampaignSpec& spec, std::size_t flight, std::size_t controller) {
  return flight_config(spec, flight::ConfigTemplate(spec.base_yaml, {}, spec.name), flight,
                       controller);
}

FlightConfig flight_config(const CampaignSpec& spec, const flight::ConfigTemplate& base,
                           std::size_t flight, std::size_t controller) {
  FlightConfig f;
  for (int attempt = 0; attempt < spec.max_attempts; ++attempt) {
    f.draw = draw(spec, flight, attempt);
    f.attempts = attempt + 1;
    // The draws, then the pass's controller (parse_drawn: the draws go onto the base resolved
    // once for these, not onto its text).
    std::vector<std::string> o = {"controller.type=" + spec.controllers[controller]};
    for (std::string& fallback : io::fallback_overrides(
             spec.base_controller, *io::parse_controller_type(spec.controllers[controller])))
      o.push_back(std::move(fallback));
    // Only the last attempt's refusal is recorded: the others are not worded as the text's.
    const auto refusal = attempt + 1 == spec.max_attempts ? io::ConfigTemplate::Refusal::kWorded
                                                          : io::ConfigTemplate::Refusal::kUnworded;
    try {
      f.config = base.parse_drawn(f.draw.overrides, o, refusal);
      f.valid = true;
      f.message.clear();
      return f;
    } catch (const ConfigError& e) {
      f.message = e.what();
    }
  }
  return f;
}

namespace {

// One job made ready to fly: its record (final already when the configuration was refused or
// the trajectory is infeasible) and, otherwise, its flight.
struct PreparedJob {
  FlightRecord record;
  flight::StartedFlight flight;
};

PreparedJob prepare_job(const CampaignSpec& spec, const flight::ConfigTemplate& base,
                        std::size_t job, flight::FlightCaches& caches) {
  const std::size_t nc = spec.controllers.size();
  PreparedJob p;
  FlightRecord& r = p.record;
  r.flight = job / nc;
  r.controller = spec.controllers[job % nc];
  FlightConfig f = flight_config(spec, base, r.flight, job % nc);
  r.attempts = f.attempts;
  r.draw = std::move(f.draw);
  if (!f.valid) {
    r.status = FlightRecord::Status::kInvalid;
    r.message = f.message;
    return p;
  }
  try {
    p.flight = flight::start_flight(f.config, {}, &caches);
    p.flight.session->set_logging(false);
  } catch (const InfeasibleTrajectoryError& e) {
    r.status = FlightRecord::Status::kInfeasible;
    r.message = e.what();
  } catch (const ConfigError& e) {  // refused by the simulator's own validation
    r.status = FlightRecord::Status::kInvalid;
    r.message = e.what();
  }
  return p;
}

FlightRecord finish_job(const CampaignSpec& spec, PreparedJob& p) {
  FlightRecord r = std::move(p.record);
  if (!p.flight.session) return r;
  sim::FlightResult res = p.flight.session->finish();
  r.summary = res.summary;
  r.summary.wall_time_s = r.summary.realtime_factor = 0.0;  // machine-dependent: not recorded
  if (res.diverged) {
    r.status = FlightRecord::Status::kDiverged;
    r.diverged_at_s = res.summary.flown_s;
    r.message = res.message;
  } else if (r.summary.max_abs_error_m.norm3d > spec.failure.max_error_m) {
    r.status = FlightRecord::Status::kExceeded;
    r.message = fmt::format("max 3-D error {:.4g} m beyond failure.max_error_m = {:.4g} m",
                            r.summary.max_abs_error_m.norm3d, spec.failure.max_error_m);
  }
  return r;
}

// Jobs [first, first + count) on the calling thread, up to LockstepFlights::kLanes at once.
// The thread's caches: its flights mostly check one trajectory and design one LQR.
void fly_group(const CampaignSpec& spec, const flight::ConfigTemplate& base, std::size_t first,
               std::size_t count, FlightRecord* out, flight::FlightCaches& caches) {
  std::vector<PreparedJob> jobs;
  jobs.reserve(count);
  sim::LockstepFlights lockstep;
  for (std::size_t j = 0; j < count; ++j) {
    jobs.push_back(prepare_job(spec, base, first + j, caches));
    const flight::StartedFlight& f = jobs.back().flight;
    if (f.session) lockstep.add(*f.session, *f.controller);
  }
  lockstep.run();
  for (std::size_t j = 0; j < count; ++j) out[j] = finish_job(spec, jobs[j]);
}

}  // namespace

FlightRecord run_job(const CampaignSpec& spec, std::size_t job) {
  return run_job(spec, flight::ConfigTemplate(spec.base_yaml, {}, spec.name), job);
}

FlightRecord run_job(const CampaignSpec& spec, const flight::ConfigTemplate& base,
                     std::size_t job) {
  FlightRecord r;
  flight::FlightCaches caches;
  fly_group(spec, base, job, 1, &r, caches);
  return r;
}

std::vector<FlightRecord> run_jobs(const CampaignSpec& spec, std::size_t first, std::size_t last,
                                   const RunOptions& options) {
  FF_DEMAND(first <= last);
  const std::size_t n = last - first;
  std::vector<FlightRecord> out(n);
  unsigned threads = options.threads ? options.threads : std::thread::hardware_concurrency();
  threads =
      std::max(1u, std::min<unsigned>(threads, static_cast<unsigned>(std::max<std::size_t>(n, 1))));
  // Threads take groups of consecutive jobs, each group flown in lockstep.
  const std::size_t group = static_cast<std::size_t>(sim::LockstepFlights::kLanes);
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex error_mutex;
  std::exception_ptr error;
  const auto worker = [&] {
    // Each thread parses the base once (yaml-cpp's trees are not shared between threads).
    std::optional<flight::ConfigTemplate> base;
    flight::FlightCaches caches;
    for (std::size_t i; (i = next.fetch_add(group)) < n;) {
      const std::size_t count = std::min(group, n - i);
      try {
        throw_if_cancelled();  // between groups of flights: Ctrl-C within one group's time
        if (!base) base.emplace(spec.base_yaml, io::ConfigDefaults{}, spec.name);
        fly_group(spec, *base, first + i, count, &out[i], caches);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = n;
      }
      done.fetch_add(count);
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker);
  if (options.progress) {
    // The calling thread reports while the pool flies; then it joins the work.
    std::thread reporter_work(worker);
    while (done.load() < n && !error) {
      options.progress(done.load(), n);
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    reporter_work.join();
    options.progress(done.load(), n);
  } else {
    worker();
  }
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  return out;
}

}  // namespace flatflight::campaign
