#pragma once
// One name table per enumeration: the words a configuration, a command line or a log uses for
// its values. Printing, parsing and the "use one of" list of an error message all read the same
// table, so a new value is one row and cannot be printed under one name and parsed under
// another.
//
// An enumeration E takes part by declaring, next to E, a function found by argument-dependent
// lookup:
//     std::span<const EnumName<E>> enum_names(E);
// whose rows list every value that has a name (a value without a row prints as "?").

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace flatflight {

template <class E>
struct EnumName {
  E value;
  const char* name;
};

/// The name of v in its table; "?" for a value without a row.
template <class E>
const char* enum_name(E v) {
  for (const EnumName<E>& row : enum_names(E{}))
    if (row.value == v) return row.name;
  return "?";
}

/// The value named `name` in E's table; nullopt for any other word.
template <class E>
std::optional<E> parse_enum(std::string_view name) {
  for (const EnumName<E>& row : enum_names(E{}))
    if (name == row.name) return row.value;
  return std::nullopt;
}

/// The table's names in order, separated by sep (", " for "use one of ..." messages).
template <class E>
std::string enum_choices(const char* sep = ", ") {
  std::string s;
  for (const EnumName<E>& row : enum_names(E{}))
    s += (s.empty() ? "" : sep) + std::string(row.name);
  return s;
}

/// The name table of a table of rows that each carry their value and name (a registry such as
/// controller_registry.h's), in the rows' order.
template <class Row, class E, std::size_t N>
std::array<EnumName<E>, N> names_of_rows(const Row (&rows)[N], E Row::*value,
                                         const char* Row::*name) {
  std::array<EnumName<E>, N> names{};
  for (std::size_t i = 0; i < N; ++i) names[i] = {rows[i].*value, rows[i].*name};
  return names;
}

/// The row whose `value` member is v; nullptr when none is.
template <class Row, class E, std::size_t N>
const Row* find_row(const Row (&rows)[N], E Row::*value, E v) {
  for (const Row& r : rows)
    if (r.*value == v) return &r;
  return nullptr;
}

}  // namespace flatflight
