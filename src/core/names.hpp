// Names of enum values, one table per enum: the name of a value, the value of
// a name, and the list of names for error messages. A table replaces a
// switch written once per direction, so a value and its name are defined in
// one place.
#pragma once
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace vp {

template <class E, std::size_t N>
using NameTable = std::array<std::pair<E, std::string_view>, N>;

// The name of v; `fallback` for a value outside the table (a corrupt enum).
template <class E, std::size_t N>
std::string name_of(const NameTable<E, N>& table, E v, std::string_view fallback = "?") {
  for (const auto& [value, name] : table)
    if (value == v) return std::string(name);
  return std::string(fallback);
}

template <class E, std::size_t N>
std::optional<E> value_of(const NameTable<E, N>& table, std::string_view s) {
  for (const auto& [value, name] : table)
    if (name == s) return value;
  return std::nullopt;
}

// "a, b or c" (with `last` before the final name).
template <class E, std::size_t N>
std::string names_of(const NameTable<E, N>& table, std::string_view last = " or ") {
  std::string out;
  for (std::size_t k = 0; k < N; ++k) {
    if (k > 0) out += k + 1 == N ? last : std::string_view(", ");
    out += table[k].second;
  }
  return out;
}

}  // namespace vp
