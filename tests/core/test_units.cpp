#include <doctest/doctest.h>

#include "dustcake/core/error.hpp"
#include "dustcake/core/units.hpp"
#include "support/approx.hpp"

using namespace dustcake;
using namespace dustcake::units;

TEST_CASE("quantities with unit suffixes parse to SI") {
  CHECK_REL(parse_quantity("0.6um", dim::length, "radius"), 0.6e-6, 1e-15);
  CHECK_REL(parse_quantity("0.6 µm", dim::length, "radius"), 0.6e-6, 1e-15);
  CHECK_REL(parse_quantity("0.6micron", dim::length, "radius"), 0.6e-6, 1e-15);
  CHECK_REL(parse_quantity("20 A", dim::length, "xi"), 2e-9, 1e-15);
  CHECK_REL(parse_quantity("20Å", dim::length, "xi"), 2e-9, 1e-15);
  CHECK_REL(parse_quantity("25 mJ/m^2", dim::surface_energy, "gamma"), 0.025, 1e-15);
  CHECK_REL(parse_quantity("25 erg/cm^2", dim::surface_energy, "gamma"), 0.025, 1e-15);
  CHECK_REL(parse_quantity("2.78e11 dyn/cm^2", dim::pressure, "E*"), 2.78e10, 1e-15);
  CHECK_REL(parse_quantity("54 GPa", dim::pressure, "E"), 54e9, 1e-15);
  CHECK_REL(parse_quantity("2.65 g/cm^3", dim::density, "rho"), 2650, 1e-15);
  CHECK_REL(parse_quantity("2650 kg m^-3", dim::density, "rho"), 2650, 1e-15);
  CHECK_REL(parse_quantity("1.2m/s", dim::velocity, "v"), 1.2, 1e-15);
  CHECK_REL(parse_quantity("120 cm/s", dim::velocity, "v"), 1.2, 1e-15);
  CHECK_REL(parse_quantity("5e-8 N", dim::force, "F"), 5e-8, 1e-15);
  CHECK_REL(parse_quantity("1 ns", dim::time, "dt"), 1e-9, 1e-15);
  CHECK_REL(parse_quantity("+3 erg", dim::energy, "E"), 3e-7, 1e-15);
  CHECK_REL(parse_quantity("0.17", dim::dimensionless, "nu"), 0.17, 1e-15);
  // surface energy and stiffness share a dimension
  CHECK_REL(parse_quantity("942.5 dyn/cm", dim::surface_energy, "k"), 0.9425, 1e-15);
}

TEST_CASE("missing, unknown and mismatched units are errors naming the parameter") {
  CHECK_THROWS_WITH_AS(parse_quantity("0.6", dim::length, "--radius"), doctest::Contains("--radius"), InputError);
  CHECK_THROWS_WITH_AS(parse_quantity("0.6", dim::length, "--radius"), doctest::Contains("unit is required"), InputError);
  CHECK_THROWS_WITH_AS(parse_quantity("0.6 furlong", dim::length, "--radius"), doctest::Contains("furlong"), InputError);
  CHECK_THROWS_WITH_AS(parse_quantity("0.6 s", dim::length, "--radius"), doctest::Contains("is s"), InputError);
  CHECK_THROWS_AS(parse_quantity("abc", dim::length, "--radius"), InputError);
  CHECK_THROWS_AS(parse_quantity("", dim::length, "--radius"), InputError);
  CHECK_THROWS_AS(parse_quantity("1e999 m", dim::length, "--radius"), InputError);
  CHECK_THROWS_AS(parse_quantity("1 m/", dim::length, "--radius"), InputError);
  CHECK(parse_quantity("3", dim::length, "x", true) == 3.0);  // bare SI when explicitly allowed
}

TEST_CASE("dimension text") {
  CHECK(to_string(dim::pressure) == "kg m^-1 s^-2");
  CHECK(si_symbol(dim::force) == "N");
  CHECK(si_symbol(dim::dimensionless).empty());
}
