#pragma once
// Typed exceptions of dustcake. The library never calls exit(); the CLI turns these into messages and
// non-zero exit codes. Messages name the parameter, its value and the allowed range.
#include <stdexcept>
#include <string>

namespace dustcake {

/// Base class of every error dustcake throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A user-supplied value is invalid: names the parameter, the value given and what is allowed.
class InputError : public Error {
 public:
  InputError(std::string parameter, std::string value, std::string allowed);
  const std::string& parameter() const noexcept { return m_parameter; }
  const std::string& value() const noexcept { return m_value; }
  const std::string& allowed() const noexcept { return m_allowed; }

 private:
  std::string m_parameter, m_value, m_allowed;
};

/// Reading or writing a file failed (missing, malformed, not writable).
class IoError : public Error {
 public:
  using Error::Error;
};

/// A physics routine was asked for something outside its domain (e.g. an overlap beyond rupture).
class DomainError : public Error {
 public:
  using Error::Error;
};

/// Shortest round-trip text of a double ("1e-06", "0.17").
std::string format_number(double v);

/// Throws InputError unless lo < v < hi (open) / lo <= v (closed) as flagged. `unit` is appended to
/// the value and bounds in the message ("radius = -1e-06 m; allowed: > 0 m").
void require_in_range(const std::string& parameter, double v, double lo, double hi, const std::string& unit = "",
                      bool lo_inclusive = false, bool hi_inclusive = false);
/// Throws InputError unless v > 0 and finite.
void require_positive(const std::string& parameter, double v, const std::string& unit = "");

}  // namespace dustcake
