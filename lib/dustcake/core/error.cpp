#include "dustcake/core/error.hpp"

#include <charconv>
#include <cmath>
#include <limits>

namespace dustcake {

InputError::InputError(std::string parameter, std::string value, std::string allowed)
    : Error("invalid " + parameter + " = " + value + "; allowed: " + allowed),
      m_parameter(std::move(parameter)),
      m_value(std::move(value)),
      m_allowed(std::move(allowed)) {}

std::string format_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

void require_in_range(const std::string& parameter, double v, double lo, double hi, const std::string& unit,
                      bool lo_inclusive, bool hi_inclusive) {
  const bool lo_ok = std::isinf(lo) ? true : (lo_inclusive ? v >= lo : v > lo);
  const bool hi_ok = std::isinf(hi) ? true : (hi_inclusive ? v <= hi : v < hi);
  if (std::isfinite(v) && lo_ok && hi_ok) return;
  const std::string u = unit.empty() ? "" : " " + unit;
  std::string allowed;
  if (!std::isinf(lo) && !std::isinf(hi)) {
    allowed = (lo_inclusive ? "[" : "(") + format_number(lo) + ", " + format_number(hi) + (hi_inclusive ? "]" : ")") + u;
  } else if (!std::isinf(lo)) {
    allowed = std::string(lo_inclusive ? ">= " : "> ") + format_number(lo) + u;
  } else if (!std::isinf(hi)) {
    allowed = std::string(hi_inclusive ? "<= " : "< ") + format_number(hi) + u;
  } else {
    allowed = "a finite number";
  }
  throw InputError(parameter, format_number(v) + u, allowed);
}

void require_positive(const std::string& parameter, double v, const std::string& unit) {
  require_in_range(parameter, v, 0.0, std::numeric_limits<double>::infinity(), unit);
}

}  // namespace dustcake
