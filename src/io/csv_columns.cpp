#include "flatflight/io/csv_columns.h"

#include <sstream>

#include "csv_line.h"
#include "flatflight/core/errors.h"
#include "flatflight/io/input_file.h"

namespace flatflight::io {

std::map<std::string, std::vector<double>> read_csv_columns(
    const std::string& path, const std::vector<std::string>& wanted,
    const std::vector<std::string>& optional) {
  std::istringstream in(read_input_file(path, "log", kMaxCsvBytes));
  std::string line;
  int n = 0;
  std::vector<std::string> header;
  while (header.empty() && std::getline(in, line)) {
    ++n;
    const auto nonblank = line.find_first_not_of(" \t\r");
    if (nonblank == std::string::npos || line[nonblank] == '#') continue;
    for (std::string_view f : csv_fields(line)) header.emplace_back(f);
  }
  if (header.empty()) throw ConfigError(path + ": no header line (the column names)");
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < header.size(); ++i) index.emplace(header[i], i);
  std::map<std::string, std::size_t> take;
  for (const std::string& w : wanted) {
    const auto it = index.find(w);
    if (it == index.end())
      throw ConfigError(path + ":" + std::to_string(n) + ": no column '" + w +
                        "' in the header (needed: every one of its columns is named)");
    take[w] = it->second;
  }
  for (const std::string& w : optional)
    if (const auto it = index.find(w); it != index.end()) take[w] = it->second;
  std::map<std::string, std::vector<double>> out;
  for (const auto& [name, col] : take) out[name];
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    ++n;
    const auto nonblank = line.find_first_not_of(" \t\r");
    if (nonblank == std::string::npos || line[nonblank] == '#') continue;
    if (++rows > kMaxCsvRows)
      throw ConfigError(path + ":" + std::to_string(n) + ": more than " +
                        std::to_string(kMaxCsvRows) + " rows is not allowed");
    const std::vector<std::string_view> f = csv_fields(line);
    if (f.size() != header.size())
      throw ConfigError(path + ":" + std::to_string(n) + ": " + std::to_string(f.size()) +
                        " columns, the header has " + std::to_string(header.size()));
    for (const auto& [name, col] : take) {
      const std::optional<double> v = csv_number(f[col]);
      if (!v)
        throw ConfigError(path + ":" + std::to_string(n) + ": " + name + " = '" +
                          std::string(f[col].substr(0, 40)) + "' is not a number");
      out[name].push_back(*v);
    }
  }
  return out;
}

}  // namespace flatflight::io
