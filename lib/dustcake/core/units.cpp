#include "dustcake/core/units.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "dustcake/core/error.hpp"

namespace dustcake::units {

Dimension operator*(Dimension a, Dimension b) {
  return {a.mass + b.mass, a.length + b.length, a.time + b.time};
}
Dimension operator/(Dimension a, Dimension b) {
  return {a.mass - b.mass, a.length - b.length, a.time - b.time};
}

std::string to_string(Dimension d) {
  std::string out;
  auto add = [&](const char* sym, int e) {
    if (e == 0) return;
    if (!out.empty()) out += ' ';
    out += sym;
    if (e != 1) {
      out += '^';
      out += std::to_string(e);
    }
  };
  add("kg", d.mass);
  add("m", d.length);
  add("s", d.time);
  return out.empty() ? "1" : out;
}

std::string si_symbol(Dimension d) {
  if (d == dim::dimensionless) return "";
  if (d == dim::force) return "N";
  if (d == dim::energy) return "J";
  if (d == dim::pressure) return "Pa";
  if (d == dim::surface_energy) return "J m^-2";
  if (d == dim::velocity) return "m s^-1";
  return to_string(d);
}

namespace {

struct Named {
  std::string_view name;
  double to_si;
  Dimension dim;
  bool prefixable;
};

// Units accepted in input text. Prefixable units take the SI prefixes below.
const std::vector<Named>& unit_table() {
  static const std::vector<Named> t = {
      {"m", 1.0, dim::length, true},
      {"g", 1e-3, dim::mass, true},
      {"s", 1.0, dim::time, true},
      {"N", 1.0, dim::force, true},
      {"J", 1.0, dim::energy, true},
      {"Pa", 1.0, dim::pressure, true},
      {"W", 1.0, {1, 2, -3}, true},
      {"Hz", 1.0, {0, 0, -1}, true},
      {"dyn", 1e-5, dim::force, false},
      {"erg", 1e-7, dim::energy, false},
      {"bar", 1e5, dim::pressure, true},
      {"A", 1e-10, dim::length, false},
      {"Å", 1e-10, dim::length, false},
      {"angstrom", 1e-10, dim::length, false},
      {"micron", 1e-6, dim::length, false},
      {"rad", 1.0, dim::dimensionless, false},
      {"deg", std::numbers::pi / 180.0, dim::dimensionless, false},
      {"min", 60.0, dim::time, false},
      {"h", 3600.0, dim::time, false},
  };
  return t;
}

const std::vector<std::pair<std::string_view, double>>& prefixes() {
  static const std::vector<std::pair<std::string_view, double>> p = {
      {"G", 1e9}, {"M", 1e6}, {"k", 1e3}, {"c", 1e-2}, {"m", 1e-3}, {"u", 1e-6},
      {"µ", 1e-6}, {"μ", 1e-6}, {"n", 1e-9}, {"p", 1e-12}, {"f", 1e-15}};
  return p;
}

bool lookup(std::string_view sym, Unit& out) {
  for (const auto& u : unit_table()) {
    if (u.name == sym) {
      out = {u.to_si, u.dim};
      return true;
    }
  }
  for (const auto& [pre, f] : prefixes()) {
    if (sym.size() > pre.size() && sym.substr(0, pre.size()) == pre) {
      const auto rest = sym.substr(pre.size());
      for (const auto& u : unit_table()) {
        if (u.prefixable && u.name == rest) {
          out = {f * u.to_si, u.dim};
          return true;
        }
      }
    }
  }
  return false;
}

bool is_symbol_char(unsigned char c) { return std::isalpha(c) || c >= 0x80; }

}  // namespace

Unit parse_unit(std::string_view text, const std::string& parameter) {
  Unit result;
  std::size_t i = 0;
  bool divide = false;
  bool any = false;
  auto fail = [&](const std::string& why) -> Unit {
    throw InputError(parameter + " unit", "\"" + std::string(text) + "\"",
                     why + " (units: m, g, s, N, J, Pa, dyn, erg, bar, A, micron, rad, deg with SI prefixes "
                           "G M k c m u n p f; combine with '/', '*', ' ' and '^n', e.g. mJ/m^2, g/cm^3)");
  };
  while (i < text.size()) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == ' ' || c == '*' || c == '.' || c == '\t') {
      ++i;
      continue;
    }
    if (c == '/') {
      if (divide) return fail("two '/' in a row");
      divide = true;
      ++i;
      continue;
    }
    if (!is_symbol_char(c)) return fail("unexpected character '" + std::string(1, static_cast<char>(c)) + "'");
    std::size_t j = i;
    while (j < text.size() && is_symbol_char(static_cast<unsigned char>(text[j]))) ++j;
    const auto sym = text.substr(i, j - i);
    Unit u;
    if (!lookup(sym, u)) return fail("unknown unit '" + std::string(sym) + "'");
    int exponent = 1;
    i = j;
    if (i < text.size() && text[i] == '^') {
      ++i;
      int e = 0;
      auto [ptr, ec] = std::from_chars(text.data() + i, text.data() + text.size(), e);
      if (ec != std::errc{}) return fail("'^' must be followed by an integer");
      exponent = e;
      i = static_cast<std::size_t>(ptr - text.data());
    }
    if (divide) exponent = -exponent;
    divide = false;
    result.to_si *= std::pow(u.to_si, exponent);
    result.dimension = result.dimension * Dimension{u.dimension.mass * exponent, u.dimension.length * exponent,
                                                    u.dimension.time * exponent};
    any = true;
  }
  if (divide) return fail("expression ends with '/'");
  if (!any) return fail("empty unit");
  return result;
}

double parse_quantity(std::string_view text, Dimension expected, const std::string& parameter,
                      bool allow_bare_si) {
  std::size_t b = 0, e = text.size();
  while (b < e && std::isspace(static_cast<unsigned char>(text[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(text[e - 1]))) --e;
  const std::string_view s = text.substr(b, e - b);
  const std::string expect_txt =
      expected == dim::dimensionless ? "a plain number" : "a number with a unit of " + to_string(expected);
  double value = 0.0;
  // from_chars does not accept a leading '+'.
  const std::size_t skip_plus = (!s.empty() && s[0] == '+') ? 1 : 0;
  auto [ptr, ec] = std::from_chars(s.data() + skip_plus, s.data() + s.size(), value);
  if (ec != std::errc{} || s.empty()) {
    throw InputError(parameter, "\"" + std::string(text) + "\"", expect_txt + " (e.g. " +
                                                                     (expected == dim::length ? "0.6um" : "1.5") + ")");
  }
  const std::string_view rest = s.substr(static_cast<std::size_t>(ptr - s.data()));
  if (!std::isfinite(value)) throw InputError(parameter, std::string(text), "a finite number");
  std::size_t k = 0;
  while (k < rest.size() && std::isspace(static_cast<unsigned char>(rest[k]))) ++k;
  if (k == rest.size()) {
    if (expected == dim::dimensionless || allow_bare_si) return value;
    throw InputError(parameter, "\"" + std::string(text) + "\"",
                     "a unit is required: " + expect_txt + " (e.g. \"" + std::string(s) + " " +
                         (si_symbol(expected).empty() ? "m" : si_symbol(expected)) + "\")");
  }
  const Unit u = parse_unit(rest.substr(k), parameter);
  if (!(u.dimension == expected)) {
    throw InputError(parameter, "\"" + std::string(text) + "\"",
                     expect_txt + "; \"" + std::string(rest.substr(k)) + "\" is " + to_string(u.dimension));
  }
  return value * u.to_si;
}

}  // namespace dustcake::units
