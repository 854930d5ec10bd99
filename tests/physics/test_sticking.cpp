// Critical sticking velocities (physics.md Table D) and the PD08 asperity calibration (section 6).
#include <doctest/doctest.h>

#include <cmath>

#include "dustcake/contact/pair.hpp"
#include "dustcake/contact/report.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/core/material.hpp"
#include "dustcake/core/units.hpp"
#include "support/approx.hpp"

using namespace dustcake;
using namespace dustcake::contact;
namespace u = dustcake::units;

namespace {
struct V {
  double dt, ch, br, cy;
};
V velocities(const Material& m, double r0, Geometry g) {
  const auto p = pair_properties(m, r0, g);
  const auto& j = p.jkr;
  return {v_crit_dominik_tielens(j.gamma, j.E_star, j.R, m.density), v_crit_chokshi(j.gamma, j.E_star, j.R, m.density),
          v_crit_energy(p.E_break, p.mu), v_crit_energy(p.E_cycle, p.mu)};
}
}  // namespace

TEST_CASE("sticking velocities, PD08 silica (physics.md Table D)") {
  const Material m = find_material("silica-pd08");
  const V f06 = velocities(m, 0.6e-6, Geometry::sphere_flat);
  CHECK_PRINTED(f06.dt, 0.0486, 3);  // eq. 4.3 gives 0.0486 m/s, not the 0.18 the seed quotes (section 9.1)
  CHECK_PRINTED(f06.ch, 0.1752, 4);
  CHECK_PRINTED(f06.br, 0.191, 3);
  CHECK_PRINTED(f06.cy, 0.149, 3);
  const V s06 = velocities(m, 0.6e-6, Geometry::sphere_sphere);
  CHECK_PRINTED(s06.dt, 0.0865, 3);
  CHECK_PRINTED(s06.ch, 0.312, 3);
  CHECK_PRINTED(s06.br, 0.170, 3);
  CHECK_PRINTED(s06.cy, 0.133, 3);
  const V f025 = velocities(m, 0.25e-6, Geometry::sphere_flat);
  CHECK_PRINTED(f025.dt, 0.101, 3);
  CHECK_PRINTED(f025.ch, 0.363, 3);
  CHECK_PRINTED(f025.br, 0.396, 3);
  CHECK_PRINTED(f025.cy, 0.309, 3);
  // The seed's "0.18 m/s" is reproduced by the 3.86 prefactor or by 1/2 m v^2 = E_break, not by eq. 4.3.
  CHECK(std::abs(f06.ch - 0.18) < 0.01);
  CHECK(std::abs(f06.br - 0.18) < 0.015);
  CHECK(std::abs(f06.dt - 0.18) > 0.1);
}

TEST_CASE("sticking velocities of other sets, sphere-sphere (physics.md Table D)") {
  struct Row {
    const char* name;
    double r0;
    V v;
    int digits;
  };
  const Row rows[] = {{"silica-seizinger", 0.6e-6, {0.072, 0.259, 0.141, 0.110}, 2},
                      {"silica-seizinger", 0.1e-6, {0.320, 1.15, 0.629, 0.490}, 3},
                      {"ice-wada", 0.1e-6, {3.89, 14.0, 7.65, 5.95}, 3},
                      {"ice-dt97", 0.1e-6, {11.6, 41.7, 22.7, 17.7}, 3}};
  for (const auto& r : rows) {
    CAPTURE(r.name);
    CAPTURE(r.r0);
    const V v = velocities(find_material(r.name), r.r0, Geometry::sphere_sphere);
    CHECK_PRINTED(v.dt, r.v.dt, r.digits);
    CHECK_PRINTED(v.ch, r.v.ch, r.digits);
    CHECK_PRINTED(v.br, r.v.br, 3);
    CHECK_PRINTED(v.cy, r.v.cy, r.v.cy < 0.2 ? 3 : 3);
  }
}

TEST_CASE("energy content of the closed forms (physics.md section 5)") {
  // 1.07 with the equal-sphere mu means 1/2 mu v^2 = 0.40 Fc delta_c; 3.86 with the flat mu means 1.30 Fc delta_c.
  const Material m = find_material("silica-pd08");
  const auto ss = pair_properties(m, 0.6e-6, Geometry::sphere_sphere);
  const auto sf = pair_properties(m, 0.6e-6, Geometry::sphere_flat);
  const double v1 = v_crit_dominik_tielens(ss.jkr.gamma, ss.jkr.E_star, ss.jkr.R, m.density);
  const double v2 = v_crit_chokshi(sf.jkr.gamma, sf.jkr.E_star, sf.jkr.R, m.density);
  CHECK_PRINTED(0.5 * ss.mu * v1 * v1 / (ss.jkr.Fc * ss.jkr.delta_c), 0.40, 2);
  CHECK_PRINTED(0.5 * sf.mu * v2 * v2 / (sf.jkr.Fc * sf.jkr.delta_c), 1.30, 3);
  // "9.6" of the Pencil Code: 1/2 mu v^2 = 9.59 gamma^(5/3) R^(4/3) E*^(-2/3)
  const auto& j = ss.jkr;
  CHECK_PRINTED(0.5 * ss.mu * v1 * v1 / (std::pow(j.gamma, 5. / 3) * std::pow(j.R, 4. / 3) * std::pow(j.E_star, -2. / 3)),
                9.59, 3);
}

TEST_CASE("asperity model: calibration at 1.2 m/s (0.6 um on a flat) and the prediction at 0.25 um") {
  const Material m = find_material("silica-pd08");
  const auto f06 = pair_properties(m, 0.6e-6, Geometry::sphere_flat);
  const auto f025 = pair_properties(m, 0.25e-6, Geometry::sphere_flat);
  const double E_kin = 0.5 * f06.mu * 1.2 * 1.2;
  CHECK_PRINTED(E_kin / u::erg, 1.726e-8, 4);
  // As printed (eq. 4.9 prefactor 2.5^(3/5)): a_max = 38.26 nm, eps = 3.70e2 erg/cm^2 (3.66e2 with E_break).
  const auto printed = HertzPrefactor::pd08_printed;
  CHECK_PRINTED(impact_max_contact_radius(E_kin, f06.jkr, printed) / u::nm, 38.26, 4);
  const double eps_p = calibrate_asperity_epsilon(1.2, f06.mu, f06.jkr, StickingEnergy::hysteresis_cycle, printed);
  CHECK_PRINTED(eps_p / u::erg_per_cm2, 3.70e2, 3);
  CHECK_PRINTED(calibrate_asperity_epsilon(1.2, f06.mu, f06.jkr, StickingEnergy::breaking, printed) / u::erg_per_cm2,
                3.66e2, 3);
  // Hertz-consistent prefactor (4/3)(15/8)^(3/5) = 1.944: eps = 3.49e2 erg/cm^2 (section 6, last bullet).
  CHECK_PRINTED(hertz_prefactor(HertzPrefactor::hertz), 1.944, 4);
  CHECK_PRINTED(hertz_prefactor(HertzPrefactor::pd08_printed), 1.733, 4);
  const double eps_h =
      calibrate_asperity_epsilon(1.2, f06.mu, f06.jkr, StickingEnergy::hysteresis_cycle, HertzPrefactor::hertz);
  CHECK_PRINTED(eps_h / u::erg_per_cm2, 3.49e2, 3);
  // Round trip: the calibrated eps gives back 1.2 m/s.
  CHECK_REL(v_crit_asperity(eps_h, f06.mu, f06.jkr, StickingEnergy::hysteresis_cycle, HertzPrefactor::hertz), 1.2, 1e-10);
  CHECK_REL(v_crit_asperity(eps_p, f06.mu, f06.jkr, StickingEnergy::hysteresis_cycle, printed), 1.2, 1e-10);
  // Prediction at 0.25 um: exact R^(-5/6) scaling for any eps -> 2.489 m/s (measured 1.9 +- 0.4).
  for (auto pref : {HertzPrefactor::hertz, printed}) {
    const double eps = pref == printed ? eps_p : eps_h;
    const double v025 = v_crit_asperity(eps, f025.mu, f025.jkr, StickingEnergy::hysteresis_cycle, pref);
    CHECK_REL(v025, 2.489, 1e-4);
    CHECK_REL(v025, 1.2 * std::pow(0.25 / 0.6, -5.0 / 6.0), 1e-9);
  }
  // The JKR energy is ~2 % of the budget at 1.2 m/s.
  CHECK(f06.E_cycle / E_kin > 0.01);
  CHECK(f06.E_cycle / E_kin < 0.03);
}

TEST_CASE("silica-pd08 asperity parameter is its own calibration") {
  const Material m = find_material("silica-pd08");
  const auto f06 = pair_properties(m, 0.6e-6, Geometry::sphere_flat);
  const double eps =
      calibrate_asperity_epsilon(1.2, f06.mu, f06.jkr, StickingEnergy::hysteresis_cycle, HertzPrefactor::hertz);
  CHECK_REL(m.asperity_epsilon, eps, 1e-14);
  // h = eps / Y: 3.55 nm for Y = 104 MPa and 0.0336 nm for 11 GPa (printed-prefactor eps, section 6).
  const double eps_p = calibrate_asperity_epsilon(1.2, f06.mu, f06.jkr, StickingEnergy::hysteresis_cycle,
                                                  HertzPrefactor::pd08_printed);
  CHECK_PRINTED(eps_p / 104e6 / u::nm, 3.55, 3);
  CHECK_PRINTED(eps_p / 11e9 / u::nm, 0.0336, 3);
}

TEST_CASE("calibration below the JKR threshold is refused") {
  const Material m = find_material("silica-pd08");
  const auto f06 = pair_properties(m, 0.6e-6, Geometry::sphere_flat);
  CHECK_THROWS_AS(calibrate_asperity_epsilon(0.1, f06.mu, f06.jkr, StickingEnergy::hysteresis_cycle, HertzPrefactor::hertz),
                  DomainError);
  CHECK_THROWS_AS(calibrate_asperity_epsilon(-1, f06.mu, f06.jkr, StickingEnergy::hysteresis_cycle, HertzPrefactor::hertz),
                  InputError);
}

TEST_CASE("PD08 impact estimate at 1 m/s: ~1 GPa centre, p = 104 MPa at r/a = 0.9148 (section 6 checks)") {
  const Material m = find_material("silica-pd08");
  AnalyticRequest req;
  req.material = m;
  req.radius = 0.6e-6;
  req.geometry = Geometry::sphere_flat;
  req.impact_velocity = 1.0;
  req.impact_time = 1e-9;
  req.yield_pressure = 104e6;
  const auto rep = analytic_report(req);
  const Json& im = *rep.json.find("impact");
  CHECK_PRINTED(im.find("force_N")->as_number() / u::dyn, 0.2398, 4);
  CHECK_PRINTED(im.find("contact_radius_m")->as_number() / u::nm, 39.75, 4);
  CHECK_REL(im.find("central_pressure_Pa")->as_number(), 1.023e9, 0.005);
  CHECK_REL(im.find("yield_radius_fraction")->as_number(), 0.9148, 0.005);
  CHECK_PRINTED(im.find("yield_area_fraction")->as_number(), 0.837, 3);  // "83.7 % of the area"
  // "close to 1 GPa" as the seed says; 0.2 E = 10.8 GPa ("11 GPa")
  CHECK(std::abs(im.find("central_pressure_Pa")->as_number() / 1e9 - 1.0) < 0.05);
  CHECK_PRINTED(0.2 * m.youngs_modulus / 1e9, 10.8, 3);
}
