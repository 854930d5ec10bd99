#pragma once
// Relative and absolute comparisons for physics tests. doctest::Approx's default scale of 1 makes tiny SI
// values pass anything, so tests use these instead (their own tests are in tests/support/test_approx.cpp).
#include <cmath>
#include <sstream>
#include <string>

namespace dustcake::test {

/// true when |a - b| <= rtol |b| (b is the reference, must be non-zero).
inline bool rel_close(double a, double b, double rtol) {
  return std::isfinite(a) && std::isfinite(b) && b != 0.0 && std::abs(a - b) <= rtol * std::abs(b);
}
/// true when |a| <= tol.
inline bool abs_small(double a, double tol) { return std::isfinite(a) && std::abs(a) <= tol; }
/// Relative closeness to a reference printed with `digits` significant digits: within half a unit in the
/// last printed digit (plus 1e-12 relative slack for round-off).
inline bool matches_printed(double a, double printed, int digits) {
  if (!(printed != 0.0)) return false;
  const double e = std::floor(std::log10(std::abs(printed)));
  const double half_ulp = 0.5 * std::pow(10.0, e - (digits - 1));
  return std::isfinite(a) && std::abs(a - printed) <= half_ulp * (1.0 + 1e-9) + 1e-12 * std::abs(printed);
}
inline std::string describe(double a, double b) {
  std::ostringstream os;
  os.precision(10);
  os << a << " vs reference " << b << " (ratio " << a / b << ")";
  return os.str();
}

}  // namespace dustcake::test

#define CHECK_REL(a, b, rtol) CHECK_MESSAGE(::dustcake::test::rel_close((a), (b), (rtol)), ::dustcake::test::describe((a), (b)))
#define REQUIRE_REL(a, b, rtol) REQUIRE_MESSAGE(::dustcake::test::rel_close((a), (b), (rtol)), ::dustcake::test::describe((a), (b)))
#define CHECK_PRINTED(a, b, digits) CHECK_MESSAGE(::dustcake::test::matches_printed((a), (b), (digits)), ::dustcake::test::describe((a), (b)))
