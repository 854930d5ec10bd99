#pragma once
// Small helpers shared by the subcommands: quantity options with units, output to stdout or a file.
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

}  // namespace dustcake::cli
