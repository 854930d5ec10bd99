#pragma once
// One enum <-> keyword table per enum: its to_string and its parse (with the keyword list of the error message)
// come from the same rows, so a keyword is spelled once. A value may have several rows (aliases); its first row
// gives the canonical name.
//
//   constexpr std::array<Keyword<Target>, 3> kTargets{{{Target::sphere, "sphere"}, {Target::flat, "flat"}, ...}};
//   std::string_view to_string(Target t) { return keyword_of(kTargets, t); }
//   Target parse_target(std::string_view s) { return parse_keyword(kTargets, s, "--target"); }
#include <array>
#include <cstddef>
#include <string>
#include <string_view>

#include "dustcake/core/error.hpp"

namespace dustcake {

template <class E>
struct Keyword {
  E value;
  std::string_view name;
};

/// The canonical keyword of v ("?" when the table lacks it).
template <class E, std::size_t N>
constexpr std::string_view keyword_of(const std::array<Keyword<E>, N>& table, E v) {
  for (const auto& k : table)
    if (k.value == v) return k.name;
  return "?";
}

/// The canonical keywords, "a, b or c".
template <class E, std::size_t N>
std::string keyword_list(const std::array<Keyword<E>, N>& table) {
  std::string out;
  std::size_t count = 0, written = 0;
  for (std::size_t i = 0; i < N; ++i)
    if (keyword_of(table, table[i].value) == table[i].name) ++count;
  for (std::size_t i = 0; i < N; ++i) {
    if (keyword_of(table, table[i].value) != table[i].name) continue;  // an alias
    if (written > 0) out += written + 1 == count ? " or " : ", ";
    out += table[i].name;
    ++written;
  }
  return out;
}

/// The value of keyword s (any of its rows); throws InputError naming `option`, the value and `allowed` (default:
/// keyword_list of the table).
template <class E, std::size_t N>
E parse_keyword(const std::array<Keyword<E>, N>& table, std::string_view s, const std::string& option,
                const std::string& allowed = "") {
  for (const auto& k : table)
    if (k.name == s) return k.value;
  throw InputError(option, std::string(s), allowed.empty() ? keyword_list(table) : allowed);
}

}  // namespace dustcake
