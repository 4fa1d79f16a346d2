#include "flatflight/campaign/campaign_report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "flatflight/core/errors.h"

namespace flatflight::campaign {
namespace {

// The error statistics reported, by name, from a flight's summary.
struct Metric {
  const char* name;
  double (*get)(const FlightSummary&);
};
const Metric kMetrics[] = {
    {"rms_3d_m", [](const FlightSummary& s) { return s.rms_error_m.norm3d; }},
    {"max_3d_m", [](const FlightSummary& s) { return s.max_abs_error_m.norm3d; }},
    {"max_3d_whole_flight_m",
     [](const FlightSummary& s) { return s.max_abs_error_whole_flight_m.norm3d; }},
    {"rms_heading_rad", [](const FlightSummary& s) { return s.rms_heading_error_rad; }},
    {"saturated_fraction", [](const FlightSummary& s) { return s.saturated_fraction; }},
};

std::string csv_text(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return q + "\"";
}

}  // namespace

std::string flights_csv(const CampaignSpec& spec, const std::vector<FlightRecord>& records) {
  return flights_csv_header(spec) + flights_csv_rows(records);
}

std::string flights_csv_header(const CampaignSpec& spec) {
  std::string out = "flight,controller,status,attempts";
  for (const auto& c : value_columns(spec)) {
    out += ',';
    out += csv_text(c);
  }
  out +=
      ",rms_n_m,rms_e_m,rms_d_m,rms_3d_m,max_n_m,max_e_m,max_d_m,max_3d_m,"
      "max_3d_whole_flight_m,rms_heading_rad,max_heading_rad,saturated_fraction,flown_s,"
      "diverged_at_s,message\n";
  return out;
}

std::string flights_csv_rows(const std::vector<FlightRecord>& records) {
  std::string out;
  for (const FlightRecord& r : records) {
    out += fmt::format("{},{},{},{}", r.flight, r.controller, to_string(r.status), r.attempts);
    for (double v : r.draw.values) out += fmt::format(",{}", v);
    const FlightSummary& s = r.summary;
    out += fmt::format(",{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", s.rms_error_m.north,
                       s.rms_error_m.east, s.rms_error_m.down, s.rms_error_m.norm3d,
                       s.max_abs_error_m.north, s.max_abs_error_m.east, s.max_abs_error_m.down,
                       s.max_abs_error_m.norm3d, s.max_abs_error_whole_flight_m.norm3d,
                       s.rms_heading_error_rad, s.max_abs_heading_error_rad, s.saturated_fraction,
                       s.flown_s, r.diverged_at_s, csv_text(r.message));
  }
  return out;
}

namespace {
// Splits one CSV line (the quoting csv_text writes).
std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> f(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        f.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        f.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      f.emplace_back();
    } else {
      f.back() += c;
    }
  }
  return f;
}
}  // namespace

std::vector<FlightRecord> records_from_csv(const CampaignSpec& spec, const std::string& csv) {
  const std::size_t nv = value_columns(spec).size();
  const std::size_t fields = 4 + nv + 15;
  std::vector<FlightRecord> out;
  std::size_t pos = csv.find('\n');
  if (pos == std::string::npos) throw ConfigError("campaign results: no header line");
  std::size_t line_no = 1;
  while (++pos < csv.size()) {
    const std::size_t end = csv.find('\n', pos);
    const std::string line =
        csv.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
    pos = end == std::string::npos ? csv.size() : end;
    ++line_no;
    if (line.empty()) continue;
    const auto f = split_csv(line);
    if (f.size() != fields)
      throw ConfigError(fmt::format("campaign results: line {} has {} fields, not {}", line_no,
                                    f.size(), fields));
    const auto num = [&](std::size_t i) {
      char* e = nullptr;
      const double v = std::strtod(f[i].c_str(), &e);
      if (e == f[i].c_str() || *e != 0)
        throw ConfigError(fmt::format("campaign results: line {} field {} = '{}' is not a number",
                                      line_no, i + 1, f[i]));
      return v;
    };
    FlightRecord r;
    r.flight = static_cast<std::size_t>(num(0));
    r.controller = f[1];
    bool known = false;
    for (auto st : {FlightRecord::Status::kOk, FlightRecord::Status::kDiverged,
                    FlightRecord::Status::kInfeasible, FlightRecord::Status::kInvalid,
                    FlightRecord::Status::kExceeded})
      if (f[2] == to_string(st)) {
        r.status = st;
        known = true;
      }
    if (!known)
      throw ConfigError(fmt::format("campaign results: line {}: status '{}'", line_no, f[2]));
    r.attempts = static_cast<int>(num(3));
    for (std::size_t i = 0; i < nv; ++i) r.draw.values.push_back(num(4 + i));
    std::size_t k = 4 + nv;
    FlightSummary& s = r.summary;
    s.rms_error_m = {num(k), num(k + 1), num(k + 2), num(k + 3)};
    s.max_abs_error_m = {num(k + 4), num(k + 5), num(k + 6), num(k + 7)};
    s.max_abs_error_whole_flight_m.norm3d = num(k + 8);
    s.rms_heading_error_rad = num(k + 9);
    s.max_abs_heading_error_rad = num(k + 10);
    s.saturated_fraction = num(k + 11);
    s.flown_s = num(k + 12);
    r.diverged_at_s = num(k + 13);
    r.message = f[k + 14];
    out.push_back(std::move(r));
  }
  return out;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(v.size())));
  return v[std::clamp<std::size_t>(rank, 1, v.size()) - 1];
}

nlohmann::json summary_json(const CampaignSpec& spec, const std::vector<FlightRecord>& records) {
  nlohmann::json j;
  j["campaign"] = spec.name;
  j["flights"] = spec.flights;
  j["seed"] = spec.seed;
  for (const std::string& c : spec.controllers) {
    nlohmann::json k;
    std::size_t n = 0, diverged = 0, infeasible = 0, invalid = 0, exceeded = 0;
    std::vector<std::vector<double>> values(std::size(kMetrics));
    for (const FlightRecord& r : records) {
      if (r.controller != c) continue;
      ++n;
      diverged += r.status == FlightRecord::Status::kDiverged;
      infeasible += r.status == FlightRecord::Status::kInfeasible;
      invalid += r.status == FlightRecord::Status::kInvalid;
      exceeded += r.status == FlightRecord::Status::kExceeded;
      if (r.failed()) continue;
      for (std::size_t m = 0; m < std::size(kMetrics); ++m)
        values[m].push_back(kMetrics[m].get(r.summary));
    }
    k["flights"] = n;
    k["diverged"] = diverged;
    k["infeasible"] = infeasible;
    k["invalid"] = invalid;
    k["exceeded"] = exceeded;
    // Every flight that did not fly to its end within the rule is a failure: a configuration
    // the draws could not make valid too (500 invalid of 500 was "failures 0.0%").
    k["failure_rate"] =
        n ? static_cast<double>(diverged + infeasible + invalid + exceeded) / static_cast<double>(n)
          : 0.0;
    for (std::size_t m = 0; m < std::size(kMetrics); ++m) {
      nlohmann::json q;
      for (double p : {50.0, 90.0, 99.0, 100.0}) {
        const double v = percentile(values[m], p);
        q[p == 100.0 ? "max" : fmt::format("p{}", static_cast<int>(p))] =
            std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v);
      }
      k[kMetrics[m].name] = q;
    }
    j["controllers"][c] = k;
  }
  return j;
}

std::string summary_table(const CampaignSpec& spec, const std::vector<FlightRecord>& records,
                          const std::string& spec_path, std::size_t worst) {
  const nlohmann::json j = summary_json(spec, records);
  std::string t = fmt::format(
      "campaign {}: {} flights x {} controller(s), seed {}; errors over the flights that did not "
      "fail; failures: diverged, infeasible, invalid (no draw allowed){}\n",
      spec.name, spec.flights, spec.controllers.size(), spec.seed,
      std::isnan(spec.failure.max_error_m)
          ? std::string()
          : fmt::format(", max 3-D error beyond {:.4g} m (failure.max_error_m)",
                        spec.failure.max_error_m));
  t += fmt::format("  {:<12}{:>10}{:>10}{:>10}{:>10}{:>10}{:>12}{:>10}\n", "controller", "rms p50",
                   "rms p90", "rms p99", "rms max", "max p99", "failures", "invalid");
  const auto num = [](const nlohmann::json& v) {
    return v.is_null() ? std::string("-") : fmt::format("{:.4f}", v.get<double>());
  };
  for (const std::string& c : spec.controllers) {
    const auto& k = j["controllers"][c];
    t +=
        fmt::format("  {:<12}{:>10}{:>10}{:>10}{:>10}{:>10}{:>11.1f}%{:>10}\n", c,
                    num(k["rms_3d_m"]["p50"]), num(k["rms_3d_m"]["p90"]), num(k["rms_3d_m"]["p99"]),
                    num(k["rms_3d_m"]["max"]), num(k["max_3d_m"]["p99"]),
                    100.0 * k["failure_rate"].get<double>(), k["invalid"].get<std::size_t>());
  }
  std::vector<ControllerType> types;
  for (const std::string& c : spec.controllers) types.push_back(*io::parse_controller_type(c));
  t += io::controller_interfaces_text(spec.base_controller, types) +
       io::controller_gains_text(spec.base_controller, types);
  // The worst: the failures first, then the largest rms error (of a failure: up to its end).
  std::vector<const FlightRecord*> order;
  for (const FlightRecord& r : records)
    if (r.status != FlightRecord::Status::kInvalid) order.push_back(&r);
  std::stable_sort(order.begin(), order.end(), [](const FlightRecord* a, const FlightRecord* b) {
    if (a->failed() != b->failed()) return a->failed();
    return a->summary.rms_error_m.norm3d > b->summary.rms_error_m.norm3d;
  });
  if (!order.empty()) t += "worst flights (replay one alone: its config.yaml and log.csv):\n";
  for (std::size_t i = 0; i < std::min(worst, order.size()); ++i) {
    const FlightRecord& r = *order[i];
    t += fmt::format(
        "  flight {:>6} {:<12} {:<10} rms {:.4f} m   flatflight campaign {} --replay {} "
        "--controller {} --out out/replay\n",
        r.flight, r.controller, to_string(r.status), r.summary.rms_error_m.norm3d, spec_path,
        r.flight, r.controller);
  }
  return t;
}

}  // namespace flatflight::campaign
