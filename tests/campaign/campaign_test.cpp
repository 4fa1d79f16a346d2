#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <set>

#include "flatflight/campaign/batch_runner.h"
#include "flatflight/campaign/campaign_report.h"
#include "flatflight/campaign/campaign_spec.h"
#include "flatflight/campaign/counter_rng.h"
#include "flatflight/core/cancellation.h"
#include "flatflight/flight/flight_config.h"
#include "flatflight/flight/flight_setup.h"
#include "support/matchers.h"

namespace flatflight::campaign {
namespace {

const char* kSpec = R"(
set: [simulation.duration_s=6, simulation.metrics_start_s=1]
flights: 12
seed: 7
controllers: [flatness, pid_ff]
parameters:
  vehicle.mass_kg: {dist: uniform, low: 0.7, high: 1.3, scale_base: true}
  environment.wind.mean_ned_mps: {dist: uniform, low: [-3, -3, 0], high: [3, 3, 0]}
  vehicle.motor_tau_s: {dist: log_uniform, low: 0.015, high: 0.06}
  environment.mismatch.kf_fraction: {dist: normal, mean: 0, std: 0.05, low: -0.1, high: 0.1}
)";

CampaignSpec spec(const std::string& text = kSpec) { return parse_campaign(text, ".", "test"); }

TEST(CounterRng, IsAFunctionOfItsCounterAndLooksUniform) {
  const CounterRng a{7, 3, stream_of("vehicle.mass_kg")};
  EXPECT_EQ(a.word(5), a.word(5));  // no state
  const CounterRng b{7, 4, stream_of("vehicle.mass_kg")}, c{8, 3, stream_of("vehicle.mass_kg")};
  EXPECT_NE(a.word(5), b.word(5));
  EXPECT_NE(a.word(5), c.word(5));
  double sum = 0.0, sq = 0.0, nsum = 0.0, nsq = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double u = a.uniform(i);
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sq += u * u;
    const double z = a.normal(i);
    nsum += z;
    nsq += z * z;
  }
  // Mean 1/2 and variance 1/12 within 5 standard errors; the normal's 0 and 1.
  EXPECT_NEAR(sum / n, 0.5, 5 * std::sqrt(1.0 / 12 / n));
  EXPECT_NEAR(sq / n - (sum / n) * (sum / n), 1.0 / 12, 0.002);
  EXPECT_NEAR(nsum / n, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(nsq / n, 1.0, 0.02);
}

TEST(CampaignSpec, DrawsAreWithinTheirDistributionsAndScaleTheBase) {
  const CampaignSpec s = spec();
  ASSERT_EQ(s.parameters.size(), 4u);
  const double base_mass = s.parameters[0].base.at(0);
  EXPECT_DOUBLE_EQ(base_mass, flight::parse_config("", {}).vehicle.body.mass_kg);
  for (std::size_t f = 0; f < 200; ++f) {
    const Draw d = draw(s, f, 0);
    ASSERT_EQ(d.values.size(), 6u);  // mass, wind x 3, tau, kf
    EXPECT_GE(d.values[0], 0.7 * base_mass);
    EXPECT_LT(d.values[0], 1.3 * base_mass);
    EXPECT_GE(d.values[1], -3.0);
    EXPECT_LT(d.values[2], 3.0);
    EXPECT_EQ(d.values[3], 0.0);  // low = high = 0: that axis does not move
    EXPECT_GE(d.values[4], 0.015);
    EXPECT_LE(d.values[4], 0.06);
    EXPECT_GE(d.values[5], -0.1);
    EXPECT_LE(d.values[5], 0.1);
  }
}

// Quantile q of the sorted sample.
double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

TEST(CampaignSpec, EachDistributionHasItsShapeItsAxesAreIndependentAndTruncationLeavesNoMass) {
  const CampaignSpec s = spec(R"(
flights: 4000
parameters:
  vehicle.mass_kg: {dist: uniform, low: 1, high: 2}
  environment.wind.mean_ned_mps: {dist: uniform, low: [-3, -3, 0], high: [3, 3, 0]}
  vehicle.motor_tau_s: {dist: log_uniform, low: 0.01, high: 0.1}
  environment.mismatch.kf_fraction: {dist: normal, mean: 0, std: 0.05, low: -0.05, high: 0.05}
  trajectory.heading: {dist: choice, values: [constant, rotating, rate]}
)");
  const std::size_t n = 4000;
  std::vector<double> mass, wind_n, wind_e, tau, kf;
  std::array<int, 3> chosen{};
  for (std::size_t f = 0; f < n; ++f) {
    const Draw d = draw(s, f, 0);
    ASSERT_EQ(d.values.size(), 7u);
    mass.push_back(d.values[0]);
    wind_n.push_back(d.values[1]);
    wind_e.push_back(d.values[2]);
    tau.push_back(d.values[4]);
    kf.push_back(d.values[5]);
    ++chosen.at(static_cast<std::size_t>(d.values[6]));
  }
  // Uniform: its deciles where they belong (standard error of a decile here about 0.005).
  for (double q : {0.1, 0.5, 0.9}) EXPECT_NEAR(quantile(mass, q), 1.0 + q, 0.025) << q;
  // The axes of a vector are drawn on their own: north and east uncorrelated (|r| within 4
  // standard errors, 1/sqrt(n) = 0.016), each spread over its whole range.
  double sn = 0, se = 0, snn = 0, see = 0, sne = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sn += wind_n[i];
    se += wind_e[i];
    snn += wind_n[i] * wind_n[i];
    see += wind_e[i] * wind_e[i];
    sne += wind_n[i] * wind_e[i];
  }
  const double N = static_cast<double>(n);
  const double r = (sne / N - sn * se / (N * N)) /
                   std::sqrt((snn / N - sn * sn / (N * N)) * (see / N - se * se / (N * N)));
  EXPECT_LT(std::abs(r), 0.064) << r;
  EXPECT_NEAR(quantile(wind_e, 0.25), -1.5, 0.1);
  // Log-uniform: uniform in the logarithm, so its median is the geometric mean (0.0316 s; a
  // uniform draw in the value would put it at 0.055 s) and its quartiles 0.0178 and 0.0562.
  EXPECT_NEAR(quantile(tau, 0.5), std::sqrt(0.01 * 0.1), 0.002);
  EXPECT_NEAR(quantile(tau, 0.25), 0.01 * std::pow(10.0, 0.25), 0.0015);
  EXPECT_NEAR(quantile(tau, 0.75), 0.01 * std::pow(10.0, 0.75), 0.004);
  // Normal truncated at +-1 std: redrawn until inside, so no mass piles up at either bound (a
  // clamp would put 16% at each), symmetric about its mean, and its spread the truncated
  // normal's (std 0.54 of the untruncated: 0.027).
  const auto at = [&](double b) { return std::count(kf.begin(), kf.end(), b); };
  EXPECT_EQ(at(-0.05), 0);
  EXPECT_EQ(at(0.05), 0);
  EXPECT_NEAR(quantile(kf, 0.5), 0.0, 0.003);
  double kf_sq = 0;
  for (double x : kf) kf_sq += x * x;
  EXPECT_NEAR(std::sqrt(kf_sq / N), 0.05 * 0.5384, 0.0015);
  // A choice: each value equally likely (n/3 = 1333, standard error 30).
  for (int c : chosen) EXPECT_NEAR(c, N / 3, 120) << c;
}

TEST(CampaignReport, FlightsCsvReadByAnIndependentReaderByHeaderNameHoldsTheRecords) {
  const CampaignSpec s = spec(
      "set: [simulation.duration_s=3, simulation.metrics_start_s=0.5]\nflights: 3\n"
      "parameters:\n  environment.wind.mean_ned_mps: {dist: uniform, low: [-3, -2, 0], "
      "high: [3, 2, 0]}\n");
  const auto records = run_jobs(s, 0, 3, {});
  const std::string csv = flights_csv(s, records);
  // Lines split at commas (no field here is quoted), columns found by their header's names.
  std::vector<std::vector<std::string>> rows;
  std::size_t start = 0;
  while (start < csv.size()) {
    const std::size_t end = csv.find('\n', start);
    std::vector<std::string> fields(1);
    for (std::size_t i = start; i < end; ++i) {
      if (csv[i] == ',')
        fields.emplace_back();
      else
        fields.back().push_back(csv[i]);
    }
    rows.push_back(fields);
    start = end + 1;
  }
  ASSERT_EQ(rows.size(), 4u);
  const auto column = [&](const std::string& name) {
    const auto it = std::find(rows[0].begin(), rows[0].end(), name);
    EXPECT_NE(it, rows[0].end()) << name;
    return static_cast<std::size_t>(it - rows[0].begin());
  };
  for (std::size_t i = 0; i < 3; ++i) {
    const FlightRecord& r = records[i];
    const auto& row = rows[i + 1];
    const auto value = [&](const std::string& name) { return std::stod(row[column(name)]); };
    EXPECT_EQ(row[column("status")], "ok");
    EXPECT_EQ(value("rms_n_m"), r.summary.rms_error_m.north);
    EXPECT_EQ(value("rms_e_m"), r.summary.rms_error_m.east);
    EXPECT_EQ(value("rms_d_m"), r.summary.rms_error_m.down);
    EXPECT_EQ(value("max_3d_m"), r.summary.max_abs_error_m.norm3d);
    EXPECT_EQ(value("rms_heading_rad"), r.summary.rms_heading_error_rad);
    EXPECT_EQ(value("environment.wind.mean_ned_mps[0]"), r.draw.values[0]);
    EXPECT_EQ(value("environment.wind.mean_ned_mps[1]"), r.draw.values[1]);
    EXPECT_NE(r.summary.rms_error_m.north, r.summary.rms_error_m.east);
  }
}

TEST(CampaignSpec, AScaledVectorScalesEachAxisByItsOwnBase) {
  const CampaignSpec s = spec(
      "set: ['environment.wind.mean_ned_mps=[2, -1, 0.5]']\nflights: 50\nparameters:\n"
      "  environment.wind.mean_ned_mps: {dist: uniform, low: [0.5, 0.5, 0.5], high: [1.5, 1.5, "
      "1.5], scale_base: true}\n");
  const Vec3 base(2, -1, 0.5);
  for (std::size_t f = 0; f < 50; ++f) {
    const Draw d = draw(s, f, 0);
    for (int a = 0; a < 3; ++a) {
      const double factor = d.values[static_cast<std::size_t>(a)] / base(a);
      EXPECT_GE(factor, 0.5) << f << " axis " << a;
      EXPECT_LT(factor, 1.5) << f << " axis " << a;
    }
  }
}

TEST(CampaignSpec, AParametersDrawsDoNotDependOnTheOthers) {
  const CampaignSpec all = spec();
  CampaignSpec only_tau = all;
  only_tau.parameters = {all.parameters[2]};
  for (std::size_t f = 0; f < 20; ++f)
    EXPECT_EQ(draw(all, f, 0).values[4], draw(only_tau, f, 0).values[0]) << f;
}

TEST(CampaignSpec, BadSpecsNameTheKeyTheValueAndTheRule) {
  using flatflight::testing::ThrowsWithMessage;
  const auto bad = [](const std::string& text, const std::string& needle) {
    return ThrowsWithMessage<ConfigError>([&] { parse_campaign(text, ".", "t"); }, needle);
  };
  EXPECT_TRUE(bad("flightz: 3\n", "campaign: flightz = '3' is not allowed: unknown key"));
  EXPECT_TRUE(bad("parameters:\n  vehicle.mass_kg: {dist: uniform, low: 2, high: 1}\n",
                  "parameters.vehicle.mass_kg.low = '2' is not allowed: must be <= high (1)"));
  EXPECT_TRUE(bad("parameters:\n  vehicle.mass_kg: {dist: normal, mean: 1, std: -0.1}\n",
                  "parameters.vehicle.mass_kg.std = '-0.1' is not allowed: must be >= 0"));
  EXPECT_TRUE(bad("parameters:\n  vehicle.mass_kgg: {dist: uniform, low: 1, high: 2}\n",
                  "parameters.vehicle.mass_kgg = '' is not allowed: is not a configuration key"));
  EXPECT_TRUE(bad("parameters:\n  vehicle.mass_kg: {dist: gamma, low: 1, high: 2}\n",
                  "use uniform, normal, log_uniform or choice"));
  EXPECT_TRUE(bad("controllers: [flatness, mpc]\n",
                  "controllers = 'mpc' is not allowed: use one of flatness, lqr_no_ff, pid, "
                  "pid_ff, se3, small_angle, pd_ff"));
  EXPECT_TRUE(bad("flights: 0\n", "flights = '0' is not allowed: must be a whole number"));
  EXPECT_TRUE(bad("parameters:\n  vehicle.motor_tau_s: {dist: log_uniform, low: 0, high: 1}\n",
                  "must be > 0 for log_uniform"));
  // Once silently false, or flown with every flight invalid and exit 0.
  EXPECT_TRUE(
      bad("parameters:\n  vehicle.mass_kg: {dist: uniform, low: 1, high: 2, "
          "scale_base: ture}\n",
          "parameters.vehicle.mass_kg.scale_base = 'ture' is not allowed: must be true "
          "or false"));
  for (const char* key : {"vehicle", ".mass_kg", "vehicle.mass_kg=1", "vehicle.attitude"})
    EXPECT_TRUE(bad(std::string("parameters:\n  '") + key + "': {dist: uniform, low: 1, high: 2}\n",
                    std::string("parameters.") + key +
                        " = '' is not allowed: is not a "
                        "configuration key"))
        << key;
  EXPECT_TRUE(bad("parameters:\n  trajectory.segment_s: {dist: uniform, low: 1, high: 2}\n",
                  "is a list, not a value a campaign can draw"));
  EXPECT_TRUE(bad("flights: 1e400\n", "flights = '1e400' is not allowed: must be a finite number"));
}

TEST(BatchRunner, ADrawTheConfigurationRefusesIsDrawnAgainThenCountedInvalid) {
  // Mass ~ N(0.2, 1) kg: negative masses are refused and drawn again (attempts > 1).
  const CampaignSpec s = spec(
      "set: [simulation.duration_s=2, simulation.metrics_start_s=0.5]\nflights: 30\n"
      "parameters:\n  vehicle.mass_kg: {dist: normal, mean: 0.2, std: 1}\n");
  int redrawn = 0;
  for (std::size_t f = 0; f < 30; ++f) {
    const FlightConfig c = flight_config(s, f, 0);
    if (c.attempts > 1) ++redrawn;
    // A redraw is a new number (P(negative) = 0.42: ten refusals in a row are 2e-4 likely).
    EXPECT_TRUE(c.valid) << f << ": " << c.message;
    EXPECT_NE(draw(s, f, 0).values[0], draw(s, f, 1).values[0]);
    if (c.valid) {
      EXPECT_GT(c.config.vehicle.body.mass_kg, 0.0);
      EXPECT_EQ(c.draw.values[0], c.config.vehicle.body.mass_kg);
    }
  }
  EXPECT_GT(redrawn, 5);
  // With one attempt allowed, a negative draw is a flight recorded as invalid, with the reason.
  CampaignSpec once = s;
  once.max_attempts = 1;
  const auto records = run_jobs(once, 0, 30, {});
  std::size_t invalid = 0;
  for (const FlightRecord& r : records)
    if (r.status == FlightRecord::Status::kInvalid) {
      ++invalid;
      EXPECT_NE(r.message.find("vehicle.mass_kg"), std::string::npos) << r.message;
    }
  EXPECT_GT(invalid, 5u);
}

TEST(BatchRunner, ResultsAreTheSameBytesOnAnyThreadCountAndAJobAloneRepeatsItsRow) {
  const CampaignSpec s = spec();
  const std::size_t jobs = s.flights * s.controllers.size();
  RunOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const auto a = run_jobs(s, 0, jobs, one);
  const auto b = run_jobs(s, 0, jobs, two);
  const std::string csv = flights_csv(s, a);
  EXPECT_EQ(csv, flights_csv(s, b));
  // A slice starting elsewhere gives the same rows (what a Dask task computes).
  const auto tail = run_jobs(s, 10, jobs, two);
  for (std::size_t i = 0; i < tail.size(); ++i)
    EXPECT_EQ(flights_csv(s, {tail[i]}), flights_csv(s, {a[10 + i]})) << i;
  // The replay: the configuration alone, flown with its log, has the row's statistics.
  const FlightConfig f = flight_config(s, 5, 1);
  const sim::FlightResult full = flight::fly(f.config);
  EXPECT_EQ(full.summary.rms_error_m.norm3d, a[11].summary.rms_error_m.norm3d);
  EXPECT_EQ(full.summary.max_abs_error_m.norm3d, a[11].summary.max_abs_error_m.norm3d);
  EXPECT_EQ(a[11].controller, "pid_ff");
  EXPECT_EQ(f.config.controller.type, io::ControllerType::kPidFF);
  // No NaN anywhere; paired controllers flew the same draws.
  EXPECT_EQ(csv.find("nan"), std::string::npos);
  for (std::size_t i = 0; i + 1 < a.size(); i += 2)
    EXPECT_EQ(a[i].draw.values, a[i + 1].draw.values);
}

TEST(CampaignSpec, TheResolvedTextIsTheSameCampaignWithoutItsFiles) {
  const CampaignSpec s = spec();
  const CampaignSpec r = parse_campaign(resolved_yaml(s), "/nonexistent", "test");
  EXPECT_EQ(r.base_yaml, s.base_yaml);
  EXPECT_EQ(r.controllers, s.controllers);
  for (std::size_t f = 0; f < 30; ++f) EXPECT_EQ(draw(r, f, 0).values, draw(s, f, 0).values);
  const auto a = run_jobs(s, 0, 4, {});
  EXPECT_EQ(flights_csv(s, a), flights_csv(r, run_jobs(r, 0, 4, {})));
  // And the table read back gives the same summary.
  EXPECT_EQ(summary_json(s, records_from_csv(s, flights_csv(s, a))), summary_json(s, a));
  EXPECT_THROW(records_from_csv(s, "header\n1,2,3\n"), ConfigError);
}

TEST(CampaignReport, InvalidAndBeyondTheRuleAreFailuresAndReadBack) {
  // Flatness and pid_ff on the attitude_rates output: pid_ff's law gives no body rates, so it
  // flies attitude and yaw rate, as `compare` flies it (it was refused on every draw, and 4 of 4
  // invalid was "failures 0.0%"), and the table says so. The largest errors are a few
  // centimetres: beyond a 1 mm rule every flight fails, within a 1 m one none does.
  const std::string base =
      "set: [simulation.duration_s=3, simulation.metrics_start_s=0.5, "
      "controller.output=attitude_rates, vehicle.attitude.type=quaternion]\nflights: 4\n"
      "controllers: [flatness, pid_ff]\nmax_attempts: 2\n";
  using flatflight::testing::ThrowsWithMessage;
  const auto rate = [](const CampaignSpec& s, const std::vector<FlightRecord>& r,
                       const char* controller) {
    return summary_json(s, r)["controllers"][controller]["failure_rate"].get<double>();
  };
  const CampaignSpec tight = spec(base + "failure: {max_error_m: 0.001}\n");
  EXPECT_EQ(tight.failure.max_error_m, 0.001);
  const auto t = run_jobs(tight, 0, 8, {});
  for (const FlightRecord& r : t) {
    EXPECT_EQ(r.status, FlightRecord::Status::kExceeded) << r.controller << ": " << r.message;
    EXPECT_GT(r.summary.max_abs_error_m.norm3d, 0.001);
    EXPECT_NE(r.message.find("beyond failure.max_error_m = 0.001 m"), std::string::npos);
  }
  const FlightConfig pid_flight = flight_config(tight, 0, 1);
  ASSERT_TRUE(pid_flight.valid) << pid_flight.message;
  EXPECT_EQ(pid_flight.config.controller.lqr.output, CommandMode::kAttitudeYawRate);
  EXPECT_EQ(flight_config(tight, 0, 0).config.controller.lqr.output, CommandMode::kAttitudeRates);
  EXPECT_EQ(rate(tight, t, "pid_ff"), 1.0);
  EXPECT_EQ(rate(tight, t, "flatness"), 1.0);
  EXPECT_EQ(summary_json(tight, t)["controllers"]["flatness"]["exceeded"], 4u);
  const std::string table = summary_table(tight, t, "t.yaml", 0);
  EXPECT_NE(table.find("100.0%"), std::string::npos);
  EXPECT_NE(table.find("interface: controller.output = attitude_rates, flown by flatness; pid_ff "
                       "flies attitude and yaw rate instead"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("gains: flatness: the LQR of controller.q_* (as listed); pid_ff: kp "
                       "[18.75, 18.75, 18.75]"),
            std::string::npos)
      << table;
  // flights.csv says "exceeded", reads back, and the rule survives the resolved text.
  const std::string csv = flights_csv(tight, t);
  EXPECT_NE(csv.find(",flatness,exceeded,"), std::string::npos);
  EXPECT_EQ(summary_json(tight, records_from_csv(tight, csv)), summary_json(tight, t));
  EXPECT_EQ(parse_campaign(resolved_yaml(tight), ".", "r").failure.max_error_m, 0.001);
  const CampaignSpec loose = spec(base + "failure: {max_error_m: 1}\n");
  const auto l = run_jobs(loose, 0, 8, {});
  EXPECT_EQ(rate(loose, l, "flatness"), 0.0);
  EXPECT_EQ(rate(loose, l, "pid_ff"), 0.0);
  // A draw the configuration refuses every time: every flight invalid, and invalid is failed.
  const CampaignSpec refused = spec(
      "set: [simulation.duration_s=3]\nflights: 3\nmax_attempts: 2\nparameters:\n"
      "  vehicle.mass_kg: {dist: uniform, low: -2, high: -1}\n");
  const auto v = run_jobs(refused, 0, 3, {});
  for (const FlightRecord& r : v) EXPECT_EQ(r.status, FlightRecord::Status::kInvalid);
  EXPECT_EQ(rate(refused, v, "flatness"), 1.0);
  EXPECT_NE(summary_table(refused, v, "t.yaml", 0).find("100.0%"), std::string::npos);
  EXPECT_TRUE(ThrowsWithMessage<ConfigError>(
      [&] { spec(base + "failure: {max_error_m: -1}\n"); },
      "failure.max_error_m = '-1' is not allowed: must be in (0, 1000] m"));
  EXPECT_TRUE(ThrowsWithMessage<ConfigError>([&] { spec(base + "failure: {diverge: 1}\n"); },
                                             "failure.diverge"));
  // A course's corridor is the default rule; a given one wins.
  const std::string course =
      "set: [trajectory.type=waypoints, trajectory.corridor_m=0.2]\nflights: 2\n";
  EXPECT_EQ(spec(course).failure.max_error_m, 0.2);
  EXPECT_EQ(spec(course + "failure: {max_error_m: 0.5}\n").failure.max_error_m, 0.5);
  EXPECT_TRUE(std::isnan(spec("flights: 2\n").failure.max_error_m));
}

TEST(BatchRunner, ACancellationStopsTheFlightsOnEveryThread) {
  // simulation.force: no pre-flight check, whose own poll would stop the first flight anyway.
  const CampaignSpec s = spec(
      "set: [simulation.duration_s=2, simulation.metrics_start_s=0.5, simulation.force=true]\n"
      "flights: 12\ncontrollers: [flatness, pid]\n");
  for (unsigned threads : {1u, 2u}) {
    RunOptions o;
    o.threads = threads;
    request_cancel();
    EXPECT_THROW(run_jobs(s, 0, 24, o), Cancelled) << threads;
    clear_cancel();
  }
  EXPECT_EQ(run_jobs(s, 0, 2, {}).size(), 2u);
}

TEST(CampaignReport, PercentilesAreNearestRank) {
  std::vector<double> v(100);
  std::iota(v.begin(), v.end(), 1.0);  // 1..100
  EXPECT_EQ(percentile(v, 50), 50.0);
  EXPECT_EQ(percentile(v, 90), 90.0);
  EXPECT_EQ(percentile(v, 99), 99.0);
  EXPECT_EQ(percentile(v, 100), 100.0);
  // Between ranks the nearest rank is the next one up: of 1..10, p55 is 6 and p99 is 10.
  std::vector<double> ten(10);
  std::iota(ten.begin(), ten.end(), 1.0);
  EXPECT_EQ(percentile(ten, 55), 6.0);
  EXPECT_EQ(percentile(ten, 99), 10.0);
  EXPECT_EQ(percentile(ten, 1), 1.0);
  EXPECT_EQ(percentile({3.0}, 50), 3.0);
  EXPECT_TRUE(std::isnan(percentile({}, 50)));
}

TEST(ShippedCampaigns, EveryDrawOfEachShippedCampaignGoesOntoTheResolvedBase) {
  // The throughput of campaigns with draws depends on the draws going onto the base resolved
  // once (io::ConfigTemplate::parse_drawn) instead of onto its text: the shipped campaigns'
  // draws all do, for each of their controllers, and give what the text gives; so do the
  // refused ones drawn again (robustness.yaml's inertias break the triangle inequality about
  // every other draw), unworded.
  const std::string dir = std::string(FLATFLIGHT_SOURCE_DIR) + "/config/";
  for (const char* name : {"robustness.yaml", "unknown_vehicle.yaml"}) {
    const CampaignSpec s = load_campaign(dir + name);
    const flight::ConfigTemplate base(s.base_yaml, {}, s.name);
    const flight::ConfigTemplate text(s.base_yaml, {}, s.name);
    std::size_t valid = 0, attempts = 0;
    for (std::size_t c = 0; c < s.controllers.size(); ++c)
      for (std::size_t f = 0; f < 8; ++f) {
        const FlightConfig fc = flight_config(s, base, f, c);
        attempts += static_cast<std::size_t>(fc.attempts);
        if (!fc.valid) continue;
        ++valid;
        std::vector<std::string> all = fc.draw.overrides;
        all.push_back("controller.type=" + s.controllers[c]);
        for (std::string& o : io::fallback_overrides(s.base_controller,
                                                     *io::parse_controller_type(s.controllers[c])))
          all.push_back(std::move(o));
        EXPECT_EQ(io::dump_config(fc.config), io::dump_config(text.parse(all))) << name << f;
      }
    EXPECT_EQ(valid, 8 * s.controllers.size()) << name;
    EXPECT_EQ(base.drawn_onto_resolved(), attempts) << name;
    if (std::string(name) == "robustness.yaml") {
      EXPECT_GT(attempts, valid + 8) << name;
    }
  }
}

}  // namespace
}  // namespace flatflight::campaign

namespace flatflight::campaign {
namespace {

TEST(ShippedCampaigns, TheUnknownVehiclePairDiffersOnlyInTheEstimationAndItHelps) {
  // config/unknown_vehicle.yaml and its _untold twin: the same world and draws, the estimation
  // on and off. On their first 40 draws the estimating flights have the smaller median error
  // (measured over the 1000: 0.169 against 0.500 m rms).
  const std::string dir = std::string(FLATFLIGHT_SOURCE_DIR) + "/config/";
  CampaignSpec est = load_campaign(dir + "unknown_vehicle.yaml");
  CampaignSpec untold = load_campaign(dir + "unknown_vehicle_untold.yaml");
  EXPECT_EQ(est.flights, 1000u);
  EXPECT_EQ(est.parameters_yaml, untold.parameters_yaml);
  EXPECT_NE(est.base_yaml.find("enabled: true"), std::string::npos);
  const io::Config a = flight_config(est, 0, 0).config, b = flight_config(untold, 0, 0).config;
  EXPECT_TRUE(a.controller.lqr.disturbance.enabled);
  EXPECT_FALSE(b.controller.lqr.disturbance.enabled);
  EXPECT_EQ(a.scenario.aero, sim::AeroModel::kRotor);
  EXPECT_EQ(a.scenario.motion_capture.latency_s, b.scenario.motion_capture.latency_s);
  est.flights = untold.flights = 40;
  const auto median = [](const CampaignSpec& s) {
    std::vector<double> rms;
    for (const auto& r : run_jobs(s, 0, s.flights, RunOptions{}))
      rms.push_back(r.summary.rms_error_m.norm3d);
    std::nth_element(rms.begin(), rms.begin() + 20, rms.end());
    return rms[20];
  };
  EXPECT_LE(median(est), 0.5 * median(untold));
}

}  // namespace
}  // namespace flatflight::campaign
