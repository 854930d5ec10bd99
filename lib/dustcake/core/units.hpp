#pragma once
// One internal unit system: SI (m, kg, s). Conversion happens only at the edges: input text with a
// unit suffix is parsed here, and cgs reference values are converted with the constants below.
// See docs/units.md.
#include <string>
#include <string_view>

namespace dustcake::units {

/// Physical dimension as exponents of mass, length and time.
struct Dimension {
  int mass = 0, length = 0, time = 0;
  constexpr bool operator==(const Dimension&) const = default;
};
Dimension operator*(Dimension a, Dimension b);
Dimension operator/(Dimension a, Dimension b);
std::string to_string(Dimension d);  ///< e.g. "kg m^-1 s^-2"

namespace dim {
inline constexpr Dimension dimensionless{0, 0, 0};
inline constexpr Dimension length{0, 1, 0};
inline constexpr Dimension mass{1, 0, 0};
inline constexpr Dimension time{0, 0, 1};
inline constexpr Dimension velocity{0, 1, -1};
inline constexpr Dimension force{1, 1, -2};
inline constexpr Dimension energy{1, 2, -2};
inline constexpr Dimension pressure{1, -1, -2};        ///< also Young's modulus
inline constexpr Dimension surface_energy{1, 0, -2};   ///< J/m^2 == N/m (also a stiffness)
inline constexpr Dimension density{1, -3, 0};
}  // namespace dim

/// A parsed unit: factor to SI and dimension.
struct Unit {
  double to_si = 1.0;
  Dimension dimension{};
};

/// Parses a unit expression such as "um", "mJ/m^2", "dyn/cm^2", "g cm^-3", "kg*m^-3", "A" (angstrom).
/// Throws InputError naming `parameter` for unknown units.
Unit parse_unit(std::string_view text, const std::string& parameter = "unit");

/// Parses "<number>[ ]<unit>" into SI. A bare number is accepted only when `expected` is dimensionless
/// or `allow_bare_si` is true (then it is read as SI). The unit's dimension must equal `expected`.
/// Examples: parse_quantity("0.6um", dim::length, "radius") == 6e-7;
///           parse_quantity("2.78e11 dyn/cm^2", dim::pressure, "E*") == 2.78e10.
double parse_quantity(std::string_view text, Dimension expected, const std::string& parameter,
                      bool allow_bare_si = false);

/// The SI unit symbol for a dimension as dustcake prints it ("m", "N", "J", "Pa", "kg m^-3", ...).
std::string si_symbol(Dimension d);

// cgs -> SI factors, for reference values quoted in cgs.
inline constexpr double cm = 1e-2;        ///< [m]
inline constexpr double gram = 1e-3;      ///< [kg]
inline constexpr double dyn = 1e-5;       ///< [N]
inline constexpr double erg = 1e-7;       ///< [J]
inline constexpr double erg_per_cm2 = 1e-3;  ///< [J m^-2]
inline constexpr double dyn_per_cm2 = 0.1;   ///< [Pa]
inline constexpr double g_per_cm3 = 1e3;     ///< [kg m^-3]
inline constexpr double dyn_per_cm = 1e-3;   ///< [N m^-1]
inline constexpr double micron = 1e-6;    ///< [m]
inline constexpr double nm = 1e-9;        ///< [m]
inline constexpr double angstrom = 1e-10; ///< [m]

}  // namespace dustcake::units
