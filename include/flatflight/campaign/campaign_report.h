#pragma once
// A campaign's results as text: flights.csv (one row per flight and controller, in order; every
// number in its shortest exact form, so the same campaign gives the same bytes), the summary
// (per controller: p50, p90, p99 and max of each error over the flights that did not fail, and
// the failure rate) as a table and as JSON, and the worst flights with their replay commands.
//
// Percentiles: the nearest-rank definition, p = the ceil(p/100 n)-th smallest of n values.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "flatflight/campaign/batch_runner.h"

namespace flatflight::campaign {

std::string flights_csv(const CampaignSpec& spec, const std::vector<FlightRecord>& records);
/// The header line of flights.csv alone, and its rows alone (what a cluster's task returns).
std::string flights_csv_header(const CampaignSpec& spec);
std::string flights_csv_rows(const std::vector<FlightRecord>& records);
/// The records of flights.csv text (what summary_json and summary_table need of them; the
/// drawn values' texts are not restored). Throws ConfigError for a malformed table.
std::vector<FlightRecord> records_from_csv(const CampaignSpec& spec, const std::string& csv);

/// The nearest-rank percentile of values (p in (0, 100]); NaN for no values.
double percentile(std::vector<double> values, double p);

nlohmann::json summary_json(const CampaignSpec& spec, const std::vector<FlightRecord>& records);

/// The table; spec_path names the spec in the replay commands.
std::string summary_table(const CampaignSpec& spec, const std::vector<FlightRecord>& records,
                          const std::string& spec_path, std::size_t worst = 5);

}  // namespace flatflight::campaign
