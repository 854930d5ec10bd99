#include "dustcake/core/format.hpp"

#include "dustcake/reader/text.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace dustcake {

std::string format_human(double v, int digits) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (v == 0) return "0";  // also -0
  digits = std::clamp(digits, 1, 17);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string format_human(double v, const std::string& unit, int digits) {
  return unit.empty() ? format_human(v, digits) : format_human(v, digits) + " " + unit;
}

std::string printable(std::string_view s) { return reader::printable(s); }

std::string xml_escape(std::string_view s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) {
    if (c == '&') o += "&amp;";
    else if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

}  // namespace dustcake
