#pragma once
// Small helpers shared by the subcommands: quantity options with units, output to stdout or a file.
#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdlib>
#include <iostream>
#include <string>

#include "dustcake/core/error.hpp"
#include "dustcake/core/units.hpp"

namespace dustcake::cli {

/// Parses an option value with a required unit ("0.6um"); names the option in errors.
inline double quantity(const std::string& text, units::Dimension d, const std::string& option) {
  return units::parse_quantity(text, d, option);
}

/// Parses "lo:hi" (two quantities) into SI. A unit written once at the end applies to both ends
/// ("0.05:3m/s"). With allow_bare_si, numbers without any unit are read in SI ("0.05:3" = m/s).
inline std::pair<double, double> quantity_range(const std::string& text, units::Dimension d, const std::string& option,
                                                bool allow_bare_si = false) {
  auto q = [&](const std::string& t) { return units::parse_quantity(t, d, option, allow_bare_si); };
  const auto colon = text.find(':');
  if (colon == std::string::npos) {
    const double v = q(text);
    return {v, v};
  }
  std::string lo = text.substr(0, colon), hi = text.substr(colon + 1);
  // "0.05:3m/s": the unit written once at the end applies to both ends.
  auto has_unit = [](const std::string& s) {
    for (char c : s)
      if (std::isalpha(static_cast<unsigned char>(c)) && c != 'e' && c != 'E') return true;
    return false;
  };
  if (!has_unit(lo) && has_unit(hi)) {
    std::size_t k = 0;
    while (k < hi.size() && (std::isdigit(static_cast<unsigned char>(hi[k])) || hi[k] == '.' || hi[k] == 'e' ||
                             hi[k] == 'E' || hi[k] == '-' || hi[k] == '+'))
      ++k;
    lo += hi.substr(k);
  }
  return {q(lo), q(hi)};
}

/// A validator for unsigned 64-bit options (seeds): digits only, at most 2^64 - 1. (CLI11 alone wraps "-1"
/// around and saturates "18446744073709551616" to 2^64 - 1.)
inline CLI::Validator fits_uint64() {
  return CLI::Validator(
      [](std::string& v) -> std::string {
        if (v.empty() || v.find_first_not_of("0123456789") != std::string::npos)
          return "must be an integer 0 .. 18446744073709551615 (2^64 - 1), got " + v;
        errno = 0;
        (void)std::strtoull(v.c_str(), nullptr, 10);
        if (errno == ERANGE) return "must be at most 18446744073709551615 (2^64 - 1), got " + v;
        return "";
      },
      "INTEGER 0 .. 2^64-1");
}

}  // namespace dustcake::cli
