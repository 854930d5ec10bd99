#include <doctest/doctest.h>

#include <cstdio>
#include <fstream>

#include "dustcake_test_source_dir.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/core/material.hpp"
#include "support/approx.hpp"

using namespace dustcake;

TEST_CASE("built-in materials are valid, named and cited") {
  const auto& mats = builtin_materials();
  REQUIRE(mats.size() >= 4);
  for (const char* n : {"silica-pd08", "silica-seizinger", "ice-dt97", "ice-wada"}) {
    CAPTURE(n);
    const Material m = find_material(n);
    CHECK(m.name == n);
    CHECK_NOTHROW(m.validate());
    CHECK_FALSE(m.references.empty());
  }
  const Material s = find_material("silica-pd08");
  CHECK(s.surface_energy == 0.025);
  CHECK_REL(s.density, 2650.0, 1e-15);
  CHECK_REL(s.xi_crit, 2e-9, 1e-15);
  CHECK_REL(s.pair_effective_modulus(), 2.78e10, 1e-15);
  const Material i = find_material("ice-dt97");
  CHECK_REL(i.surface_energy, 0.370, 1e-15);
}

TEST_CASE("unknown material lists the available ones") {
  CHECK_THROWS_WITH_AS(find_material("unobtainium"), doctest::Contains("silica-pd08"), InputError);
}

TEST_CASE("TOML materials with unit suffixes, round trip through material_to_toml") {
  const char* text = R"(
name = "my-silica"
surface_energy = "25 mJ/m^2"
youngs_modulus = "5.4e11 dyn/cm^2"
poisson_ratio = 0.17
density = "2.65 g/cm^3"
xi_crit = "2 nm"
asperity_epsilon = "370 erg/cm^2"
default_radius = "0.75um"
references = ["test"]
)";
  const Material m = material_from_toml(text, "test.toml");
  CHECK(m.name == "my-silica");
  CHECK_REL(m.surface_energy, 0.025, 1e-15);
  CHECK_REL(m.youngs_modulus, 54e9, 1e-15);
  CHECK_REL(m.density, 2650, 1e-15);
  CHECK_REL(m.xi_crit, 2e-9, 1e-15);
  CHECK_REL(m.asperity_epsilon, 0.37, 1e-15);
  CHECK_REL(m.default_radius, 0.75e-6, 1e-15);
  const Material back = material_from_toml(material_to_toml(m), "roundtrip");
  CHECK(back.surface_energy == m.surface_energy);
  CHECK(back.youngs_modulus == m.youngs_modulus);
  CHECK(back.density == m.density);
  CHECK(back.xi_crit == m.xi_crit);
  CHECK(back.asperity_epsilon == m.asperity_epsilon);
  CHECK(back.default_radius == m.default_radius);
  CHECK(back.references == m.references);
  // Every built-in round-trips too.
  for (const auto& b : builtin_materials()) {
    const Material r = material_from_toml(material_to_toml(b), b.name);
    CHECK(r.surface_energy == b.surface_energy);
    CHECK(r.pair_effective_modulus() == b.pair_effective_modulus());
    CHECK(r.asperity_epsilon == b.asperity_epsilon);
  }
}

TEST_CASE("TOML errors: unknown keys, missing keys, missing units, out of range") {
  const std::string base = "name = \"x\"\nyoungs_modulus = \"54 GPa\"\npoisson_ratio = 0.17\n"
                           "density = \"2650 kg/m^3\"\nxi_crit = \"2 nm\"\n";
  CHECK_NOTHROW(material_from_toml(base + "surface_energy = \"25 mJ/m^2\"\n"));
  CHECK_THROWS_WITH_AS(material_from_toml(base + "surface_energy = \"25 mJ/m^2\"\ncolour = \"red\"\n"),
                       doctest::Contains("colour"), InputError);
  CHECK_THROWS_WITH_AS(material_from_toml(base), doctest::Contains("surface_energy"), InputError);
  CHECK_THROWS_WITH_AS(material_from_toml(base + "surface_energy = 0.025\n"), doctest::Contains("unit"), InputError);
  CHECK_THROWS_WITH_AS(material_from_toml(base + "surface_energy = \"-25 mJ/m^2\"\n"),
                       doctest::Contains("surface_energy"), InputError);
  CHECK_THROWS_WITH_AS(material_from_toml(base + "surface_energy = \"25 mJ/m^2\"\npoisson_ratio = 0.7\n"),
                       doctest::Contains(""), Error);  // duplicate key: TOML syntax error
  CHECK_THROWS_WITH_AS(material_from_toml("name = \"x\"\nsurface_energy = \"25 mJ/m^2\"\nyoungs_modulus = \"54 GPa\"\n"
                                          "poisson_ratio = 0.7\ndensity = \"2650 kg/m^3\"\nxi_crit = \"2 nm\"\n"),
                       doctest::Contains("poisson_ratio"), InputError);
  CHECK_THROWS_AS(material_from_toml("this is not toml"), IoError);
  // A text key that is not a string is named with the value as written (never read as "").
  const std::string rest = "youngs_modulus = \"54 GPa\"\npoisson_ratio = 0.17\ndensity = \"2650 kg/m^3\"\n"
                           "xi_crit = \"2 nm\"\nsurface_energy = \"25 mJ/m^2\"\n";
  CHECK_THROWS_WITH_AS(material_from_toml("name = 5\n" + rest), doctest::Contains("name = 5; allowed: a string"),
                       InputError);
  CHECK_THROWS_WITH_AS(material_from_toml("name = \"x\"\ndescription = true\n" + rest),
                       doctest::Contains("description = true"), InputError);
}

TEST_CASE("materials load from a .toml path") {
  const std::string path = "test_material_tmp.toml";
  {
    std::ofstream f(path);
    f << material_to_toml(find_material("ice-wada"));
  }
  const Material m = find_material(path);
  CHECK(m.name == "ice-wada");
  std::remove(path.c_str());
  CHECK_THROWS_AS(find_material("does-not-exist.toml"), IoError);
}

TEST_CASE("shipped material files equal the built-ins") {
  for (const auto& b : builtin_materials()) {
    CAPTURE(b.name);
    const Material f = load_material_toml(std::string(DUSTCAKE_SOURCE_DIR) + "/tables/materials/" + b.name + ".toml");
    CHECK(f.name == b.name);
    CHECK(f.surface_energy == b.surface_energy);
    CHECK(f.youngs_modulus == b.youngs_modulus);
    CHECK(f.poisson_ratio == b.poisson_ratio);
    CHECK(f.density == b.density);
    CHECK(f.xi_crit == b.xi_crit);
    CHECK(f.asperity_epsilon == b.asperity_epsilon);
    CHECK(f.pair_effective_modulus() == b.pair_effective_modulus());
    CHECK(f.default_radius == b.default_radius);
    CHECK(f.rolling_multiplier == b.rolling_multiplier);
    CHECK(f.sliding_multiplier == b.sliding_multiplier);
    CHECK(f.twisting_multiplier == b.twisting_multiplier);
    CHECK(f.references == b.references);
  }
}
