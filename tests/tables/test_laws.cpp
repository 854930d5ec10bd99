// Published laws (tables/laws.hpp): their constants against what can be checked, their limits, and the ratio of a
// table quantity to a law.
#include <doctest/doctest.h>

#include <cmath>

#include "dustcake/contact/pair.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/core/material.hpp"
#include "dustcake/tables/demo.hpp"
#include "dustcake/tables/fits.hpp"
#include "dustcake/tables/laws.hpp"
#include "support/approx.hpp"

using namespace dustcake;
using namespace dustcake::tables;

TEST_CASE("laws: constants and limits") {
  const Material ice = find_material("ice-wada");
  const double r0 = 0.1e-6;
  // E_roll = 6 pi^2 gamma R xi_crit, R = r0/2: ice 0.1 J/m^2, 8 A -> 2.369e-16 J; E_roll / r0^3 = 2.369e5 Pa.
  const double er = laws::rolling_energy(ice, r0);
  CHECK_REL(er, 6 * M_PI * M_PI * 0.1 * 0.05e-6 * 8e-10, 1e-12);
  const auto k = laws::kataoka2013_compressive(ice, r0);
  const auto t23 = laws::tatsuuma2023_compressive(ice, r0);
  // Both tend to (E_roll / r0^3) phi^3 for phi -> 0 (the rolling-dominated limit).
  const double p3 = er / (r0 * r0 * r0) * 1e-9;
  CHECK_REL(k.value(1e-3), p3, 0.01);
  CHECK_REL(t23.value(1e-3), p3, 0.005);
  // (1/phi - 1/phi_max)^-3 diverges at phi_max: 0.33 (Kataoka et al. 2013), 0.74 (Tatsuuma et al. 2023).
  CHECK(std::isinf(k.value(0.34)));
  CHECK(std::isfinite(t23.value(0.7)));
  CHECK(std::isinf(t23.value(0.75)));
  // Tatsuuma et al. 2019: 6e5 Pa phi^1.8 at r0 = 0.1 um and gamma = 0.1 J/m^2; T ~ gamma / r0.
  CHECK_REL(laws::tatsuuma2019_tensile(ice, 0.1e-6).value(1.0), 6e5, 1e-12);
  CHECK_REL(laws::tatsuuma2019_tensile(ice, 0.2e-6).value(0.3), 3e5 * std::pow(0.3, 1.8), 1e-12);
  const Material si = find_material("silica-pd08");
  CHECK_REL(laws::tatsuuma2019_tensile(si, 0.6e-6).value(0.3), 6e5 * (0.1 / 0.6) * 0.25 * std::pow(0.3, 1.8), 1e-12);
  // The omnidirectional set miluphcuda defaults to meets its hard-coded plateau 31.45166 Pa at phi = 0.125.
  CHECK_REL(laws::omnidirectional_sirono().value(sirono::phi_plateau), sirono::plateau_pa, 1e-4);
  // Teiser 2007: 30 +- 4 m/s for 1.5-um-DIAMETER grains (r0 = 0.75 um); r0^-1/2 to 0.6 um gives 33.5 m/s, not the
  // 42 m/s of treating 1.5 um as the radius.
  const auto te = laws::teiser2007_sound_speed(0.75e-6);
  CHECK_REL(te.value(0.15), 30.0, 1e-12);
  CHECK_REL(te.sigma(0.15), 4.0, 1e-12);
  CHECK_REL(laws::teiser2007_sound_speed(0.6e-6).value(0.15), 30.0 * std::sqrt(0.75 / 0.6), 1e-12);
  // Registry.
  CHECK(laws::law_names().size() == 6);
  for (const auto& n : laws::law_names()) {
    const auto l = laws::law(n, si, 0.6e-6);
    CHECK(l.name == n);
    CHECK(!l.citation.empty());
    CHECK(!l.verification.empty());
    CHECK(l.phi_min < l.phi_max);
  }
  CHECK_THROWS_AS(laws::law("nolaw", si, 0.6e-6), InputError);
  CHECK(laws::laws_for("compressive_strength", si, 0.6e-6).size() == 4);
}

TEST_CASE("laws: ratio per phi of a table quantity to a law") {
  const Table t = synthetic_demo_table(3);
  const Material si = find_material("silica-pd08");
  const auto l = laws::omnidirectional_sirono();
  const auto rows = laws::ratio_to_law(t, "compressive_strength", l, {0.2, 0.3, 0.6});
  REQUIRE(rows.size() == 3);
  for (const auto& r : rows) {
    const auto e = evaluate(t, t.at("compressive_strength"), r.phi);
    if (std::isfinite(r.law) && r.law > 0) {
      CHECK(r.ratio == e.value / l.value(r.phi));
      CHECK_REL(r.ratio_sigma, r.ratio * e.sigma / e.value, 1e-12);
    }
    CHECK(r.flags == e.flags);
  }
  CHECK(rows[0].in_law_range);
  CHECK_FALSE(rows[2].in_law_range);  // above 0.55, where the law is not stated (it diverges at 0.58)
  CHECK(std::isnan(rows[2].ratio));
  CHECK_THROWS_AS(laws::ratio_to_law(t, "viscosity", l, {0.2}), InputError);
  CHECK_THROWS_AS(laws::ratio_to_law(t, "compressive_strength", l, {1.2}), InputError);
}
