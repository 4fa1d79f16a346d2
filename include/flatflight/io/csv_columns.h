#pragma once
// A CSV file of numbers read by its header's column names (a flight log: flatflight's
// log.csv, or a real vehicle's topics exported with the same names). The first non-comment
// line is the header; every later row has one number per column.

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace flatflight::io {

constexpr std::size_t kMaxCsvBytes = 512u << 20;  ///< 512 MiB: hours of a 100 Hz log
constexpr std::size_t kMaxCsvRows = 10'000'000;

/// The columns `wanted` of the CSV at `path` (regular file, <= kMaxCsvBytes, <= kMaxCsvRows
/// rows), each as many values as rows. `optional` columns are returned when present. Throws
/// ConfigError "PATH:LINE: ..." naming a missing column, a non-number or a short row.
std::map<std::string, std::vector<double>> read_csv_columns(
    const std::string& path, const std::vector<std::string>& wanted,
    const std::vector<std::string>& optional = {});

}  // namespace flatflight::io
