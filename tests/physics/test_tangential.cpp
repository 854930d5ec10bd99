// Tangential springs (Wada et al. 2007): physics.md Table C, with the conventions as named options.
#include <doctest/doctest.h>

#include <numbers>

#include "dustcake/contact/pair.hpp"
#include "dustcake/core/material.hpp"
#include "dustcake/core/units.hpp"
#include "support/approx.hpp"

using namespace dustcake;
using namespace dustcake::contact;
namespace u = dustcake::units;

namespace {
Material with_xi(const char* name, double xi) {
  Material m = find_material(name);
  m.xi_crit = xi;
  return m;
}
}  // namespace

TEST_CASE("tangential stiffnesses and thresholds, equal spheres (physics.md Table C)") {
  struct Row {
    const char* name;
    double r0, xi;
    double k_r, E_roll, ratio, k_s, xi_s_A, kt_half, kt_eff, a0_12_A;
  };
  const Row rows[] = {
      {"silica-pd08", 0.6e-6, 20e-10, 942.5, 8.883e-9, 51.1, 6.647e5, 4.80, 1.408e-6, 7.695e-7, 11.0},
      // physics.md prints k_t(G*) = 6.156e-7 here; recomputed independently (and from its own G/2 value / (2 - nu))
      // it is 6.1555e-7, so the printed last digit is a rounding slip.
      {"silica-seizinger", 0.6e-6, 20e-10, 754.0, 7.106e-9, 59.4, 6.170e5, 4.45, 1.126e-6, 6.155e-7, 10.2},
      {"silica-seizinger", 0.1e-6, 8e-10, 754.0, 4.737e-10, 43.1, 1.869e5, 1.35, 3.129e-8, 1.710e-8, 3.1},
      {"ice-wada", 0.1e-6, 8e-10, 3770, 2.369e-9, 3.87, 7.918e4, 4.31, 1.414e-7, 8.078e-8, 10.3},
  };
  for (const auto& r : rows) {
    CAPTURE(r.name);
    CAPTURE(r.r0);
    const Material m = with_xi(r.name, r.xi);
    const auto p = pair_properties(m, r.r0, Geometry::sphere_sphere);
    PairOptions eff;
    eff.twisting_modulus = TwistingModulus::effective;
    const auto pe = pair_properties(m, r.r0, Geometry::sphere_sphere, eff);
    PairOptions kr;
    kr.rolling_critical = RollingCritical::krijt2014;
    const auto pk = pair_properties(m, r.r0, Geometry::sphere_sphere, kr);
    CHECK_PRINTED(p.k_r / u::dyn_per_cm, r.k_r, 4);
    CHECK_PRINTED(p.E_roll / u::erg, r.E_roll, 4);
    CHECK_PRINTED(p.E_roll / p.E_break, r.ratio, 3);
    CHECK_PRINTED(p.k_s / u::dyn_per_cm, r.k_s, 4);
    CHECK_PRINTED(p.xi_slide / u::angstrom, r.xi_s_A, 3);
    CHECK_PRINTED(p.k_t / u::erg, r.kt_half, 4);
    CHECK_PRINTED(pe.k_t / u::erg, r.kt_eff, 4);
    CHECK_PRINTED(pk.xi_roll / u::angstrom, r.a0_12_A, r.a0_12_A < 10 ? 2 : 3);
    CHECK_REL(p.k_r, 12.0 * std::numbers::pi * m.surface_energy, 1e-14);  // 4 Fc / R = 12 pi gamma
    CHECK_REL(p.k_t / pe.k_t, 2.0 - m.poisson_ratio, 1e-13);               // G/2 vs G* differ by (2 - nu)
  }
}

TEST_CASE("PD08 silica thresholds: M_crit, F_s,crit, eq. 4.2 and E_roll on a flat (physics.md Table C)") {
  const Material m = find_material("silica-pd08");
  const auto p = pair_properties(m, 0.6e-6, Geometry::sphere_sphere);
  CHECK_PRINTED(p.k_r * p.jkr.R * p.xi_roll / (u::dyn * u::cm), 5.655e-9, 4);
  CHECK_PRINTED(p.k_s * p.xi_slide / u::dyn, 3.189e-2, 4);
  CHECK_PRINTED(rolling_spring_energy_at_threshold(p.k_r, p.xi_roll) / u::erg, 1.885e-11, 4);
  // eq. 4.2 "e_roll = 6 pi gamma xi^2" is the spring energy at threshold; E_roll is x471 larger (section 9.2).
  CHECK_PRINTED(p.E_roll / rolling_spring_energy_at_threshold(p.k_r, p.xi_roll), 471, 3);
  const auto f = pair_properties(m, 0.6e-6, Geometry::sphere_flat);
  CHECK_PRINTED(f.E_roll / u::erg, 1.777e-8, 4);
  // E_roll = (pi/2) 4 Fc xi_crit
  CHECK_REL(p.E_roll, std::numbers::pi / 2 * 4 * p.jkr.Fc * p.xi_roll, 1e-13);
  CHECK_REL(p.phi_twist, 0.0199, 0.003);  // 1/(16 pi) = 0.019894
}

TEST_CASE("stiffening multipliers scale k_r, k_s, k_t and E_roll") {
  Material m = find_material("silica-pd08");
  const auto p0 = pair_properties(m, 0.6e-6, Geometry::sphere_sphere);
  m.rolling_multiplier = 4;
  m.sliding_multiplier = 2;
  m.twisting_multiplier = 3;
  const auto p = pair_properties(m, 0.6e-6, Geometry::sphere_sphere);
  CHECK_REL(p.k_r / p0.k_r, 4.0, 1e-14);
  CHECK_REL(p.E_roll / p0.E_roll, 4.0, 1e-14);
  CHECK_REL(p.k_s / p0.k_s, 2.0, 1e-14);
  CHECK_REL(p.k_t / p0.k_t, 3.0, 1e-14);
}

TEST_CASE("wall grain of PD08 (diameter 2e-2 cm) is within 0.6 % of a flat") {
  const Material m = find_material("silica-pd08");
  const auto wall = pair_properties(m, 0.6e-6, m, 1e-4);
  CHECK_PRINTED(wall.jkr.R / u::micron, 0.5964, 4);
  const auto flat = pair_properties(m, 0.6e-6, Geometry::sphere_flat);
  CHECK(std::abs(wall.jkr.R / flat.jkr.R - 1.0) < 0.006);
}
