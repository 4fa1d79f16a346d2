// flatflight: differential-flatness trajectory tracking for multirotors (command line).

#include <CLI/CLI.hpp>
#include <iostream>
#include <new>

#include "campaign_command.h"
#include "commands.h"
#include "flatflight/core/errors.h"
#include "identify_command.h"
#include "link_commands.h"

int main(int argc, char** argv) {
  using namespace flatflight::app;
  CLI::App app{"flatflight: fly multirotors along trajectories with differential flatness"};
  app.set_version_flag("--version", FLATFLIGHT_VERSION);
  app.require_subcommand(1);

  CommonOptions common;
  auto add_common = [&](CLI::App* sub) {
    sub->add_option("--config", common.config_paths,
                    "YAML configuration file (repeatable: merged in order, later keys win)")
        ->check(CLI::ExistingFile)
        ->take_all();
    sub->add_option("--set", common.overrides,
                    "override a value: section.key=value (repeatable), e.g. trajectory.lap_s=12")
        ->check(CLI::Validator(
            [](const std::string& s) {
              const auto eq = s.find('=');
              return eq == std::string::npos || eq == 0 || eq + 1 == s.size()
                         ? std::string("--set takes section.key=value, got '") + s.substr(0, 80) +
                               "'"
                         : std::string();
            },
            "KEY=VALUE"));
  };

  std::optional<std::string> reference_out;
  auto* reference = app.add_subcommand(
      "reference",
      "write the feed-forward profile (the data of the paper's Fig. 4) as CSV: the thrust and "
      "attitude the controller computes from the vehicle as it believes it (the scenario's "
      "mismatch applied), as `check` and `plan` do");
  add_common(reference);
  reference->add_option("--out", reference_out, "write to FILE instead of standard output");
  std::optional<std::string> reference_plot;
  reference->add_option("--plot", reference_plot,
                        "write the paper's Fig. 4 of the profile to this PNG (then the CSV goes "
                        "only to --out)");

  bool gains_json = false;
  auto* gains = app.add_subcommand("gains", "print the LQR gain and closed-loop eigenvalues");
  add_common(gains);
  gains->add_flag("--json", gains_json, "print K, S and the eigenvalues as JSON, full precision");

  auto* check = app.add_subcommand(
      "check", "print the peak of every limited quantity of the trajectory and how to fix it");
  add_common(check);

  std::optional<std::string> plan_out;
  auto* plan = app.add_subcommand(
      "plan", "plan a waypoint path (times, corridor) and print it; --out writes its pieces");
  add_common(plan);
  plan->add_option("--out", plan_out,
                   "write pieces.csv, profile.csv, plan.csv (what the check limits, per sample), "
                   "plan.json and config.yaml into this directory");
  bool plan_plot = false;
  plan->add_flag("--plot", plan_plot,
                 "also write the figures into --out: top view and 3-D with the gates, inserted "
                 "points, the corridor and the speed in colour; the profile with its limits");

  bool config_reference = false;
  auto* config = app.add_subcommand("config", "print the effective configuration as YAML");
  add_common(config);
  config->add_flag("--reference", config_reference,
                   "print every key instead: kind, default and meaning (docs/configuration.md)");

  std::string fly_out = "out/fly";
  bool fly_plot = false;
  auto* fly = app.add_subcommand(
      "fly",
      "fly one simulated flight (default: the paper's experiment). Its errors are counted "
      "from simulation.metrics_start_s to simulation.metrics_end_s: a planned path whole, "
      "from 0 to its end, the 5 s hover after it reported apart; any other trajectory from a "
      "settling start, min(5 s, a quarter of the flight), to the end");
  add_common(fly);
  fly->add_option("--out", fly_out, "output directory")->capture_default_str();
  fly->add_flag("--plot", fly_plot, "also write PNG figures into the output directory");
  FlyOutputs fly_extra;
  fly->add_flag("--report", fly_extra.report,
                "also write report.html: the summary, the course from above and in 3-D, the "
                "errors, heading error, commands and rotor speeds, interactive (Plotly)");
  fly->add_flag("--animate", fly_extra.animate,
                "also write flight.mp4: the flight in 3-D over the ground, with the gates and the "
                "vehicle's airframe and labelled body axes (ffmpeg)");

  std::string compare_out = "out/compare";
  bool compare_plot = false;
  auto* compare = app.add_subcommand(
      "compare", "fly the flatness controller and the baselines on the same scenario");
  add_common(compare);
  compare->add_option("--out", compare_out, "output directory")->capture_default_str();
  compare->add_flag("--plot", compare_plot, "also write an overlay figure of every controller");
  std::optional<std::string> compare_suite;
  compare->add_option("--suite", compare_suite,
                      "fly a benchmark suite instead (aggressive: racer_5in at 10-11 m/s, 2 g, "
                      "every command mode and the baselines; unknown: the same on a vehicle "
                      "the controller does not know, with and without estimation)");

  OffboardOptions offboard_opt;
  auto* offboard = app.add_subcommand(
      "offboard", "fly the configured trajectory on a PX4 or ArduPilot vehicle over MAVLink");
  add_common(offboard);
  offboard->add_option("--connect", offboard_opt.connect,
                       "the autopilot: udpin://HOST:PORT (bind; udp:// the same), "
                       "udpout://HOST:PORT (send to), serial:///DEV:BAUD (default: "
                       "udpin://0.0.0.0:14540, PX4 SITL's; link.autopilot=ardupilot: "
                       "udpin://0.0.0.0:14550, ArduPilot SITL's)");
  offboard->add_flag("--arm", offboard_opt.arm, "arm the vehicle (otherwise the pilot arms it)");
  offboard->add_option("--out", offboard_opt.out_dir, "output directory")->capture_default_str();

  SitlOptions sitl_opt;
  auto* sitl = app.add_subcommand(
      "sitl",
      "run the simulator as a MAVLink vehicle with PX4's offboard (or ArduPilot's GUIDED) "
      "semantics");
  add_common(sitl);
  sitl->add_option("--autopilot", sitl_opt.autopilot,
                   "whose semantics: px4 (PX4 v1.15+) or ardupilot (ArduPilot Copter 4.5)")
      ->capture_default_str();
  sitl->add_option(
      "--listen", sitl_opt.listen,
      "bind here: udpin://HOST:PORT or serial:///DEV (default: udpin://127.0.0.1:14580, "
      "PX4 SITL's; ardupilot: udpin://127.0.0.1:0, a free port)");
  sitl->add_option("--partner", sitl_opt.partner,
                   "stream telemetry here until a peer speaks (udpout://HOST:PORT, or none; "
                   "default: udpout://127.0.0.1:14540; ardupilot: udpout://127.0.0.1:14550)");
  sitl->add_option("--speed", sitl_opt.speed, "simulated seconds per wall-clock second")
      ->capture_default_str();
  sitl->add_option("--duration", sitl_opt.duration_s, "stop after this simulated time [s]")
      ->capture_default_str();
  sitl->add_option("--drop", sitl_opt.drop_fraction,
                   "fraction of datagrams dropped, received and sent (seeded by simulation.seed)")
      ->capture_default_str();
  sitl->add_option("--setpoint-timeout", sitl_opt.setpoint_timeout_s,
                   "setpoints older than this: PX4's failsafe (COM_OF_LOSS_T, default 1), "
                   "ArduPilot's level hover at the height (GUID_TIMEOUT, default 3) [s]");
  sitl->add_option("--failsafe", sitl_opt.failsafe,
                   "PX4's failsafe mode: hold or land (default hold)");
  sitl->add_option("--thrust-curve", sitl_opt.thrust_curve_factor,
                   "PX4's thrust curve factor THR_MDL_FAC (default 0)");
  sitl->add_option("--guid-options", sitl_opt.guid_options,
                   "ArduPilot's GUID_OPTIONS: bit 3 (8) takes the thrust as a thrust, without it "
                   "a climb rate")
      ->capture_default_str();
  sitl->add_option("--spawn", sitl_opt.spawn, "where it stands on the ground: N,E,D [m]")
      ->capture_default_str();
  sitl->add_option(
          "--ev-ctrl", sitl_opt.ev_ctrl,
          "external vision fused into the estimate, PX4's EKF2_EV_CTRL bits (1 horizontal, "
          "2 vertical position; 0 none, PX4's default)")
      ->capture_default_str();
  sitl->add_option("--estimate", sitl_opt.estimate,
                   "the estimate: exact (the motion capture's measurement) or gps (PX4 SITL's GPS "
                   "and barometer: a bias wandering by up to about 1 m, settling after boot)")
      ->capture_default_str();
  sitl->add_option("--vrpn", sitl_opt.vrpn_port,
                   "serve the simulated motion capture over VRPN on this port (3883 is VRPN's; 0: "
                   "a free one, printed; -1: not)")
      ->capture_default_str();
  sitl->add_option("--vrpn-tracker", sitl_opt.vrpn_tracker, "the VRPN tracker's name")
      ->capture_default_str();
  sitl->add_option("--vrpn-frame", sitl_opt.vrpn_frame,
                   "the VRPN stream's world frame: z_up, y_up, enu or ned (link.mocap.frame)")
      ->capture_default_str();
  sitl->add_option("--vrpn-rate", sitl_opt.vrpn_rate_hz, "VRPN poses per simulated second [Hz]")
      ->capture_default_str();
  sitl->add_option("--out", sitl_opt.out_dir,
                   "write truth.csv (the true state at 100 Hz) and events.txt here at the end");

  CampaignOptions campaign_opt;
  auto* campaign = app.add_subcommand(
      "campaign", "fly a robustness campaign (randomised flights, in parallel) or replay one");
  campaign->add_option("spec", campaign_opt.spec, "the campaign file (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  campaign->add_option("--out", campaign_opt.out_dir, "output directory")->capture_default_str();
  campaign->add_option("--threads", campaign_opt.threads, "threads (0: every core)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  campaign
      ->add_option("--replay", campaign_opt.replay,
                   "fly flight I alone: its config.yaml, log.csv and summary.json")
      ->check(CLI::NonNegativeNumber);
  campaign->add_option("--controller", campaign_opt.controller,
                       "the replayed flight's controller (default: the campaign's first)");
  campaign->add_option("--flights", campaign_opt.flights, "override the campaign's flights")
      ->check(CLI::NonNegativeNumber);
  campaign->add_flag("--plot", campaign_opt.plot,
                     "also write the figures: error CDF, error against each value, failure map "
                     "(with --replay: the flight's, as fly --plot)");
  campaign->add_option("--map", campaign_opt.map_keys,
                       "the failure map's two drawn values, KEY_X,KEY_Y (default: the first two)");
  campaign->add_option("--dask", campaign_opt.dask,
                       "fly on the Dask cluster of this scheduler, e.g. tcp://127.0.0.1:8786");

  flatflight::app::IdentifyOptions identify_opt;
  auto* identify = app.add_subcommand(
      "identify", "fit the drag, thrust scale and lags from a flight log and print the keys");
  identify->add_option("log", identify_opt.log, "the log (CSV with log.csv's column names)")
      ->required();
  identify->add_option("--config", identify_opt.config,
                       "the run's config.yaml (the mass the controller believed)");
  identify->add_option("--mass-kg", identify_opt.mass_kg,
                       "or the mass the controller believed [kg]");
  identify->add_flag("--px4", identify_opt.px4,
                     "the log is the prefix of a PX4 ULog's topics exported by ulog2csv "
                     "(PREFIX_vehicle_local_position_0.csv, ...)");
  identify
      ->add_option("--max-thrust-N", identify_opt.max_thrust_N,
                   "with --px4 and --mass-kg: the vehicle's largest thrust [N]")
      ->check(CLI::PositiveNumber);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // Help and version exit 0; every usage error exits 2 (CLI11's own codes vary).
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (*reference) return run_reference(common, reference_out, reference_plot);
    if (*gains) return run_gains(common, gains_json);
    if (*check) return run_check(common);
    if (*plan) return run_plan(common, plan_out, plan_plot);
    if (*config) return run_config(common, config_reference);
    if (*fly) {
      fly_extra.plot = fly_plot;
      return run_fly(common, fly_out, fly_extra);
    }
    if (*compare && compare_suite) {
      if (compare_plot) throw flatflight::Error("compare: --plot does not apply to --suite");
      return run_suite(common, *compare_suite, compare_out);
    }
    if (*compare) return run_compare(common, compare_out, compare_plot);
    if (*offboard) return run_offboard(common, offboard_opt);
    if (*sitl) return run_sitl(common, sitl_opt);
    if (*campaign) return run_campaign(campaign_opt);
    if (*identify) return flatflight::app::run_identify(identify_opt);
  } catch (const flatflight::Error& e) {
    std::cerr << "flatflight: error: " << e.what() << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "flatflight: error: out of memory (the configuration asks for more than this "
                 "machine has; no output was written)\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "flatflight: unexpected error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
