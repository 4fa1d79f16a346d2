#include "campaign_command.h"

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <thread>

#include "commands.h"
#include "flatflight/campaign/batch_runner.h"
#include "flatflight/campaign/campaign_report.h"
#include "flatflight/core/errors.h"
#include "flatflight/flight/flight_config.h"
#include "flatflight/flight/flight_setup.h"
#include "flatflight/io/flight_report.h"
#include "flatflight/io/output_file.h"
#include "subprocess.h"

namespace flatflight::app {
namespace {

int replay(const campaign::CampaignSpec& spec, const CampaignOptions& o) {
  const std::size_t flight = *o.replay;
  if (flight >= spec.flights)
    throw ConfigError(fmt::format("--replay = {} is not allowed: the campaign has flights 0 to {}",
                                  flight, spec.flights - 1));
  std::size_t controller = 0;
  if (o.controller) {
    const auto it = std::find(spec.controllers.begin(), spec.controllers.end(), *o.controller);
    if (it == spec.controllers.end())
      throw ConfigError("--controller = '" + o.controller->substr(0, 40) +
                        "' is not allowed: the campaign flies " +
                        fmt::format("{}", fmt::join(spec.controllers, ", ")));
    controller = static_cast<std::size_t>(it - spec.controllers.begin());
  }
  const campaign::FlightConfig f = campaign::flight_config(spec, flight, controller);
  if (!f.valid)
    throw ConfigError(fmt::format("flight {} has no allowed draw in {} attempts: {}", flight,
                                  f.attempts, f.message));
  io::RunDirectory out(o.out_dir);
  out.write("config.yaml", io::dump_config(f.config));
  const sim::FlightResult r = flight::fly(f.config);
  out.write("log.csv", io::flight_log_csv(r.log));
  out.write(
      "summary.json",
      io::summary_json(r.summary, f.config.scenario.name, io::to_string(f.config.controller.type),
                       to_string(f.config.trajectory.heading().mode), r.diverged, r.message)
              .dump(2) +
          "\n");
  if (o.plot) plot({"fly", out.staging()});  // the flight's figures, as `fly --plot` draws them
  out.commit();
  std::cout << fmt::format("campaign {}: flight {} ({}), {} attempt(s): {}\n", spec.name, flight,
                           spec.controllers[controller], f.attempts,
                           fmt::join(f.draw.overrides, " "));
  std::cout << io::summary_table(r.summary, "replayed flight");
  std::cout << "wrote " << o.out_dir << "/config.yaml, log.csv, summary.json"
            << (o.plot ? " and figures" : "") << "\n";
  return r.diverged ? kExitDiverged : 0;
}

}  // namespace

int run_campaign(const CampaignOptions& o) {
  campaign::CampaignSpec spec = campaign::load_campaign(o.spec);
  if (o.flights) {
    if (*o.flights < 1 || *o.flights > campaign::kMaxCampaignFlights)
      throw ConfigError(
          fmt::format("--flights = {} is not allowed: must be in [1, 1e6]", *o.flights));
    spec.flights = *o.flights;
  }
  if (o.replay) return replay(spec, o);
  if (o.dask) {
    // The Dask client is Python's: the package's module drives the cluster (the installed
    // package, or the build tree's beside this program).
    if (o.flights)
      throw ConfigError("--flights does not apply with --dask: set flights in the spec");
    std::vector<std::pair<std::string, std::string>> env;
    if (std::filesystem::exists(FLATFLIGHT_BUILD_PYTHON_DIR "/flatflight/campaign.py")) {
      const char* path = std::getenv("PYTHONPATH");
      env.emplace_back("PYTHONPATH", std::string(FLATFLIGHT_BUILD_PYTHON_DIR) +
                                         (path && *path ? std::string(":") + path : ""));
    }
    std::cout.flush();
    return app::run_program({FLATFLIGHT_PYTHON, "-m", "flatflight.campaign", o.spec, "--dask",
                             *o.dask, "--out", o.out_dir},
                            env);
  }
  io::RunDirectory out(o.out_dir);
  const std::size_t jobs = spec.flights * spec.controllers.size();
  const auto start = std::chrono::steady_clock::now();
  const bool tty = ::isatty(2) != 0;
  campaign::RunOptions ro;
  ro.threads = o.threads;
  double last_shown = -1.0;
  ro.progress = [&](std::size_t done, std::size_t total) {
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!tty && wall - last_shown < 5.0 && done != total) return;
    last_shown = wall;
    const double eta =
        done ? wall * static_cast<double>(total - done) / static_cast<double>(done) : 0.0;
    const int width = 30;
    const int filled = static_cast<int>(width * done / std::max<std::size_t>(total, 1));
    std::fprintf(stderr, "%s[%s%s] %zu/%zu flights, %.1f s, ETA %.1f s%s", tty ? "\r" : "",
                 std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), done,
                 total, wall, eta, tty ? "" : "\n");
    if (tty && done == total) std::fputc('\n', stderr);
  };
  const auto records = campaign::run_jobs(spec, 0, jobs, ro);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.write("flights.csv", campaign::flights_csv(spec, records));
  out.write("summary.json", campaign::summary_json(spec, records).dump(2) + "\n");
  out.write("base.yaml", spec.base_yaml);
  if (o.plot) {
    std::vector<std::string> args = {"campaign", out.staging()};
    if (o.map_keys) args.push_back(*o.map_keys);
    plot(args);
  }
  out.commit();
  std::cout << campaign::summary_table(spec, records, o.spec);
  double simulated = 0.0;
  for (const auto& r : records) simulated += r.summary.flown_s;
  std::cout << fmt::format(
      "{} flights in {:.2f} s wall: {:.0f} simulated seconds per wall second ({} threads)\n", jobs,
      wall, simulated / std::max(wall, 1e-9),
      o.threads ? o.threads : std::thread::hardware_concurrency());
  std::cout << "wrote " << o.out_dir << "/flights.csv, summary.json, base.yaml"
            << (o.plot ? " and figures" : "") << "\n";
  return 0;
}

}  // namespace flatflight::app
