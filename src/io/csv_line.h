#pragma once
// One line of a CSV file of numbers, as the path files and the log reader read it: fields split
// at commas with the blanks around each (spaces, tabs, a CR) removed, and a field read as a
// number only when all of it is one (std::from_chars: no locale, no leading '+').

#include <charconv>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace flatflight::io {

inline std::vector<std::string_view> csv_fields(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (start <= line.size()) {
    std::size_t end = line.find(',', start);
    if (end == std::string_view::npos) end = line.size();
    std::size_t a = start, b = end;
    while (a < b && (line[a] == ' ' || line[a] == '\t')) ++a;
    while (b > a && (line[b - 1] == ' ' || line[b - 1] == '\t' || line[b - 1] == '\r')) --b;
    out.push_back(line.substr(a, b - a));
    start = end + 1;
  }
  return out;
}

/// The field as a number; nullopt when it is empty or not wholly a number.
inline std::optional<double> csv_number(std::string_view field) {
  double v = 0.0;
  const auto r = std::from_chars(field.data(), field.data() + field.size(), v);
  if (field.empty() || r.ec != std::errc() || r.ptr != field.data() + field.size())
    return std::nullopt;
  return v;
}

}  // namespace flatflight::io
