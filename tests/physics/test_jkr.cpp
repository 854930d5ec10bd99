// JKR normal contact: reference values of physics.md Table A/B (recomputed from the formulas, printed to the
// digits there), identities (Table F), round trips of the a(delta) inversion.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "dustcake/contact/jkr.hpp"
#include "dustcake/contact/pair.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/core/material.hpp"
#include "dustcake/core/units.hpp"
#include "support/approx.hpp"

using namespace dustcake;
using namespace dustcake::contact;
namespace u = dustcake::units;

namespace {
// PD08 silica exactly as physics.md Table A: r0 = 0.6 um, gamma = 25 erg/cm^2, E* = 2.78e11 dyn/cm^2.
Jkr pd08(double R) { return Jkr::make(25.0 * u::erg_per_cm2, R, 2.78e11 * u::dyn_per_cm2); }
}  // namespace

TEST_CASE("PD08 Table 4.1 effective modulus from E = 54 GPa, nu = 0.17") {
  // E* = E / (2 (1 - nu^2)) = 2.7804e11 dyn/cm^2, the Table's 2.78e11.
  CHECK_PRINTED(effective_modulus(54e9, 0.17, 54e9, 0.17) / u::dyn_per_cm2, 2.7804e11, 5);
  const Material m = find_material("silica-pd08");
  CHECK(m.pair_effective_modulus() == 2.78e10);  // given directly, exactly
}

TEST_CASE("JKR scales, PD08 silica, sphere-sphere and sphere-flat (physics.md Table A)") {
  const Jkr ss = pd08(0.3e-6), sf = pd08(0.6e-6);
  CHECK_PRINTED(ss.Fc / u::dyn, 7.0686e-3, 5);
  CHECK_PRINTED(ss.a0 / u::nm, 13.178, 5);
  CHECK_PRINTED(ss.delta0 / u::nm, 0.19295, 5);
  CHECK_PRINTED(ss.delta_c / u::nm, 0.15928, 5);
  CHECK_PRINTED(ss.k_n / u::dyn_per_cm, 4.3961e5, 5);
  CHECK_PRINTED(ss.Fc * ss.delta_c / u::erg, 1.1259e-10, 5);
  CHECK_PRINTED(ss.breaking_energy() / u::erg, 1.7367e-10, 5);
  CHECK_PRINTED(ss.cycle_energy() / u::erg, 1.0532e-10, 5);

  CHECK_PRINTED(sf.Fc / u::dyn, 1.4137e-2, 5);
  CHECK_PRINTED(sf.a0 / u::nm, 20.918, 5);
  CHECK_PRINTED(sf.delta0 / u::nm, 0.24310, 5);
  CHECK_PRINTED(sf.delta_c / u::nm, 0.20068, 5);
  CHECK_PRINTED(sf.k_n / u::dyn_per_cm, 6.9784e5, 5);
  CHECK_PRINTED(sf.Fc * sf.delta_c / u::erg, 2.8370e-10, 5);
  CHECK_PRINTED(sf.breaking_energy() / u::erg, 4.3763e-10, 5);
  CHECK_PRINTED(sf.cycle_energy() / u::erg, 2.6540e-10, 5);
}

TEST_CASE("pair_properties: periods, t_c and damping constants (physics.md Table A)") {
  const Material m = find_material("silica-pd08");
  const auto ss = pair_properties(m, 0.6e-6, Geometry::sphere_sphere);
  const auto sf = pair_properties(m, 0.6e-6, Geometry::sphere_flat);
  CHECK_PRINTED(ss.mu / u::gram, 2.3977e-12 / 2, 5);
  CHECK_PRINTED(sf.mu / u::gram, 2.3977e-12, 5);
  CHECK_PRINTED(ss.t_c, 2.324e-9, 4);
  CHECK_PRINTED(ss.period, 1.0376e-8, 5);
  CHECK_PRINTED(sf.t_c, 1.845e-9, 4);
  CHECK_PRINTED(sf.period, 1.1647e-8, 5);
  CHECK_PRINTED(weak_damping_constant(ss.mu, ss.jkr.k_n) / (u::gram), 3.461e-6, 4);
  CHECK_PRINTED(weak_damping_constant(sf.mu, sf.jkr.k_n) / (u::gram), 6.167e-6, 4);
}

TEST_CASE("JKR scales of the other material sets (physics.md Table B)") {
  struct Row {
    const char* name;
    double r0, Fc_dyn, a0_nm, dc_nm, kn, Eb_erg;
    int Eb_digits;
  };
  // silica gamma = 20 (silica-seizinger), ice gamma = 100 (ice-wada), DT97 ice (ice-dt97).
  const Row rows[] = {{"silica-seizinger", 0.6e-6, 5.655e-3, 12.23, 0.1372, 4.081e5, 1.197e-10, 4},
                      {"ice-wada", 0.1e-6, 4.712e-3, 12.37, 0.8422, 5.542e4, 6.12e-10, 3},
                      {"ice-dt97", 0.1e-6, 1.744e-2, 19.13, 2.015, 8.572e4, 5.42e-9, 3}};
  for (const auto& r : rows) {
    CAPTURE(r.name);
    const auto p = pair_properties(find_material(r.name), r.r0, Geometry::sphere_sphere);
    CHECK_PRINTED(p.jkr.Fc / u::dyn, r.Fc_dyn, 4);
    CHECK_PRINTED(p.jkr.a0 / u::nm, r.a0_nm, 4);
    CHECK_PRINTED(p.jkr.delta_c / u::nm, r.dc_nm, 4);
    CHECK_PRINTED(p.jkr.k_n / u::dyn_per_cm, r.kn, 4);
    CHECK_PRINTED(p.E_break / u::erg, r.Eb_erg, r.Eb_digits);
  }
  // silicate 0.1 um (silica-seizinger constants at r0 = 0.1 um)
  const auto p = pair_properties(find_material("silica-seizinger"), 0.1e-6, Geometry::sphere_sphere);
  CHECK_PRINTED(p.jkr.Fc / u::dyn, 9.425e-4, 4);
  CHECK_PRINTED(p.jkr.a0 / u::nm, 3.705, 4);
  CHECK_PRINTED(p.jkr.delta_c / u::nm, 0.0755, 3);
  CHECK_PRINTED(p.jkr.k_n / u::dyn_per_cm, 1.236e5, 4);
  CHECK_PRINTED(p.E_break / u::erg, 1.098e-11, 4);
}

TEST_CASE("JKR identities (physics.md Table F)") {
  const Jkr j = pd08(0.3e-6);
  const double tol = 1e-10;
  CHECK(test::abs_small(force_of_radius(j.a0, j.a0, j.Fc) / j.Fc, tol));               // F(a0) = 0
  CHECK_REL(overlap_of_radius(j.a0, j.a0, j.R), j.delta0, tol);                          // delta(a0) = delta0
  CHECK(test::abs_small(doverlap_dradius(x_rupture() * j.a0, j.a0, j.R), tol));          // d delta/da = 0 at rupture
  CHECK_REL(overlap_of_radius(x_rupture() * j.a0, j.a0, j.R), -j.delta_c, tol);          // ... at delta = -delta_c
  CHECK(test::abs_small(overlap_of_radius(x_snap_in() * j.a0, j.a0, j.R) / j.delta0, tol));  // snap-in at delta = 0
  CHECK_REL(force_of_radius(x_snap_in() * j.a0, j.a0, j.Fc), -8.0 / 9.0 * j.Fc, tol);    // F(touch) = -8/9 Fc
  CHECK_REL(force_of_radius(x_rupture() * j.a0, j.a0, j.Fc), -5.0 / 9.0 * j.Fc, tol);    // F(rupture) = -5/9 Fc
  CHECK_REL(force_of_radius(x_max_tension() * j.a0, j.a0, j.Fc), -j.Fc, tol);            // max tension = -Fc
  CHECK_REL(x_snap_in(), std::pow(2.0 / 3.0, 2.0 / 3.0), 1e-15);
  CHECK_REL(x_rupture(), std::pow(6.0, -2.0 / 3.0), 1e-13);
  CHECK_REL(x_max_tension(), std::pow(4.0, -1.0 / 3.0), 1e-15);
  // Energies in units of Fc delta_c (physics.md section 2).
  const double Fd = j.Fc * j.delta_c;
  CHECK_PRINTED(elastic_energy(j.a0, j.a0, j.R, j.Fc) / Fd, -1.45370, 6);
  CHECK_PRINTED(elastic_energy(x_snap_in() * j.a0, j.a0, j.R, j.Fc) / Fd, -0.84661, 5);
  CHECK_PRINTED(elastic_energy(x_rupture() * j.a0, j.a0, j.R, j.Fc) / Fd, 0.08889, 4);
  CHECK_PRINTED(j.breaking_energy() / Fd, 1.54259, 6);
  CHECK_PRINTED(j.cycle_energy() / Fd, 0.93550, 5);
  // Fc delta_c = 24.07 gamma^(5/3) R^(4/3) E*^(-2/3) (cgs prefactor is dimensionless)
  CHECK_PRINTED(Fd / (std::pow(j.gamma, 5.0 / 3.0) * std::pow(j.R, 4.0 / 3.0) * std::pow(j.E_star, -2.0 / 3.0)), 24.07, 4);
}

TEST_CASE("numerical integral of F d delta gives the breaking and cycle energies (1e-5)") {
  const Jkr j = pd08(0.3e-6);
  // Integrate F(a) d delta(a) over a, Simpson's rule, from the rupture point to a0 / to the snap-in point.
  auto integral = [&](double x0, double x1) {
    const int n = 20000;
    const double h = (x1 - x0) * j.a0 / n;
    double s = 0.0;
    for (int i = 0; i <= n; ++i) {
      const double a = x0 * j.a0 + i * h;
      const double f = force_of_radius(a, j.a0, j.Fc) * doverlap_dradius(a, j.a0, j.R);
      s += f * (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0));
    }
    return s * h / 3.0;
  };
  const double Fd = j.Fc * j.delta_c;
  // Work done against F when pulling apart: E = -int_{rupture}^{x} F d delta
  CHECK_REL(-integral(x_rupture(), 1.0) / Fd, 1.54259, 1e-5);
  CHECK_REL(-integral(x_rupture(), x_snap_in()) / Fd, 0.93550, 1e-5);
}

TEST_CASE("a(delta) inversion: closed form and Newton round trips over the whole stable branch") {
  for (double R : {0.3e-6, 0.6e-6, 0.05e-6}) {
    const Jkr j = pd08(R);
    int n = 0;
    for (double x = x_rupture(); x < 30.0; x *= 1.013) {
      const double a = x * j.a0;
      const double d = overlap_of_radius(a, j.a0, j.R);
      const double a1 = radius_of_overlap(d, j.a0, j.R);
      const double a2 = radius_of_overlap_newton(d, j.a0, j.R, j.a0);
      // Near the rupture point the inversion is ill-conditioned (double root): da ~ sqrt(d delta), so the
      // achievable accuracy there is sqrt(machine eps); elsewhere 1e-12.
      const double tol = x < 1.2 * x_rupture() ? 1e-7 : 1e-12;
      CHECK_MESSAGE(test::rel_close(a1, a, tol), "x = " << x << " closed form " << a1 / a - 1);
      CHECK_MESSAGE(test::rel_close(a2, a, tol), "x = " << x << " Newton " << a2 / a - 1);
      CHECK_MESSAGE(test::rel_close(a1, a2, tol), "x = " << x);
      ++n;
    }
    CHECK(n > 200);
  }
}

TEST_CASE("a(delta) at the characteristic points and beyond rupture") {
  const Jkr j = pd08(0.3e-6);
  CHECK_REL(j.contact_radius(j.delta0), j.a0, 1e-13);
  CHECK_REL(j.contact_radius(0.0), x_snap_in() * j.a0, 1e-13);
  CHECK_REL(j.contact_radius(-j.delta_c), x_rupture() * j.a0, 1e-7);
  CHECK_REL(j.force(0.0), -8.0 / 9.0 * j.Fc, 1e-12);
  CHECK(test::abs_small(j.force(j.delta0) / j.Fc, 1e-12));
  CHECK_THROWS_AS(j.contact_radius(-1.01 * j.delta_c), DomainError);
}

TEST_CASE("finite-difference dF/d delta at delta0 equals k_n = (6/5) E* a0 (1e-6)") {
  const Jkr j = pd08(0.3e-6);
  const double h = 1e-4 * j.delta0;
  const double k_fd = (j.force(j.delta0 + h) - j.force(j.delta0 - h)) / (2 * h);
  CHECK_REL(k_fd, j.k_n, 1e-6);
  CHECK_REL(j.k_n, 1.2 * j.E_star * j.a0, 1e-14);
  // Energy is the integral of force: dU/d delta = F.
  const double d = 0.5 * j.delta0;
  CHECK_REL((j.energy(d + h) - j.energy(d - h)) / (2 * h), j.force(d), 1e-6);
}

TEST_CASE("loaded contact radius (eq. 4.6) and pressure profile (eq. 4.4)") {
  const Jkr j = pd08(0.6e-6);
  CHECK_REL(j.loaded_contact_radius(0.0), j.a0, 1e-13);                 // zero load gives a0
  CHECK_REL(j.loaded_contact_radius(-j.Fc), x_max_tension() * j.a0, 1e-12);  // pull-off at F = -Fc
  // Consistency with F(a): the load at radius a is F(a) (same JKR curve, w = 2 gamma).
  for (double x : {0.7, 1.0, 1.5, 3.0}) {
    CHECK_REL(j.loaded_contact_radius(force_of_radius(x * j.a0, j.a0, j.Fc)), x * j.a0, 1e-12);
  }
  // Integrated pressure equals the load: 2 pi int p(r) r dr = F(a) (Johnson's JKR distribution).
  const double a = 1.7 * j.a0;
  const int n = 200000;
  double s = 0.0;
  for (int i = 0; i < n; ++i) {  // substitution r = a sin(t) removes the edge singularity
    const double t = (i + 0.5) * (std::numbers::pi / 2) / n;
    const double r = a * std::sin(t);
    s += j.pressure(r, a) * r * a * std::cos(t);
  }
  s *= 2 * std::numbers::pi * (std::numbers::pi / 2) / n;
  CHECK_REL(s, force_of_radius(a, j.a0, j.Fc), 1e-6);
  CHECK_THROWS_AS(j.loaded_contact_radius(-1.01 * j.Fc), DomainError);
}

TEST_CASE("unit covariance: scaling lengths by lambda scales each output by its dimension") {
  // a0 ~ R^(2/3), Fc ~ R, delta0 ~ R^(1/3), k_n ~ R^(2/3), E_break ~ R^(4/3)
  const Jkr j1 = pd08(0.3e-6), j2 = pd08(0.3e-6 * 8.0);
  CHECK_REL(j2.a0 / j1.a0, 4.0, 1e-13);
  CHECK_REL(j2.Fc / j1.Fc, 8.0, 1e-13);
  CHECK_REL(j2.delta0 / j1.delta0, 2.0, 1e-13);
  CHECK_REL(j2.k_n / j1.k_n, 4.0, 1e-13);
  CHECK_REL(j2.breaking_energy() / j1.breaking_energy(), 16.0, 1e-13);
  // cgs and SI inputs agree
  const Jkr cgs = Jkr::make(25.0, 0.3e-4, 2.78e11);  // all in cgs
  const Jkr si = pd08(0.3e-6);
  CHECK_REL(cgs.Fc * u::dyn, si.Fc, 1e-14);
  CHECK_REL(cgs.a0 * u::cm, si.a0, 1e-14);
  CHECK_REL(cgs.breaking_energy() * u::erg, si.breaking_energy(), 1e-14);
}

TEST_CASE("Hertz limit: gamma -> 0 gives a Hertzian loaded radius") {
  // a^3 = 3 F R / (4 E*) as gamma -> 0
  const double R = 1e-6, E = 1e10, F = 1e-6;
  const double a = loaded_contact_radius(F, 1e-12, R, E);
  CHECK_REL(a, std::cbrt(3 * F * R / (4 * E)), 1e-4);
}

TEST_CASE("bad JKR input is refused with the parameter named") {
  CHECK_THROWS_WITH_AS(Jkr::make(-1.0, 1e-6, 1e10), doctest::Contains("surface energy"), InputError);
  CHECK_THROWS_WITH_AS(Jkr::make(0.025, 0.0, 1e10), doctest::Contains("reduced radius"), InputError);
  CHECK_THROWS_WITH_AS(Jkr::make(0.025, 1e-6, std::nan("")), doctest::Contains("effective modulus"), InputError);
}

namespace {
// The root of s^4 - p s - R delta in long double (64-bit mantissa), Newton from the double root.
double root_long(double delta, const Jkr& j, double s0) {
  const long double p = (2.0L / 3.0L) * j.a0 * std::sqrt(static_cast<long double>(j.a0)), q = static_cast<long double>(j.R) * delta;
  long double s = s0;
  for (int it = 0; it < 20; ++it) {
    const long double df = 4 * s * s * s - p;
    if (df <= 0) break;
    s -= (s * s * s * s - p * s - q) / df;
  }
  return static_cast<double>(s);
}
}  // namespace

TEST_CASE("JkrCurve: warm-started root equals the closed form to round-off along the whole stable branch") {
  // The engine solves a(delta) each step from the contact's previous s = sqrt(a) (Halley iterations, closed
  // form near rupture). Against a long-double root, the warm start must be as accurate as the closed form
  // (4 ulp), from starts as far as a step can move it (1e-2) and farther (0.3). Both are a few ulp
  // off near x = 0.4, where the root is ill-conditioned (f' small); there they differ by up to 3 ulp.
  const double eps = std::numeric_limits<double>::epsilon();
  for (double R : {0.3e-6, 0.6e-6, 0.05e-6}) {
    const Jkr j = pd08(R);
    const JkrCurve c = JkrCurve::of(j);
    double worst_warm = 0, worst_diff = 0;
    int n = 0;
    for (double x = x_rupture(); x < 30.0; x *= 1.013) {
      const double d = overlap_of_radius(x * j.a0, j.a0, j.R);
      const double s_ref = root_radius_of_overlap(d, j.a0, j.R);
      CHECK(s_ref * s_ref == radius_of_overlap(d, j.a0, j.R));
      const double s_exact = root_long(d, j, s_ref);
      if (x > 1.2 * x_rupture()) CHECK(std::abs(s_ref / s_exact - 1.0) <= 4.0 * eps);
      for (double f : {1.0, 1.0 + 1e-9, 1.0 - 1e-4, 1.0 + 1e-2, 1.0 - 1e-2, 1.3, 0.7}) {
        const double s = c.root(d, f * s_ref);
        const double e = std::abs(s / s_exact - 1.0);
        if (x > 1.2 * x_rupture()) worst_warm = std::max(worst_warm, e);  // (at the double root both are clamped)
        worst_diff = std::max(worst_diff, std::abs(s / s_ref - 1.0));
        ++n;
      }
      CHECK(c.root(d, 0.0) == s_ref);  // no start: the closed form
    }
    CHECK_MESSAGE(worst_warm <= 4.0 * eps, "R = " << R << ": warm start " << worst_warm / eps << " ulp off");
    CHECK_MESSAGE(worst_diff <= 8.0 * eps, "R = " << R << ": warm vs closed " << worst_diff / eps << " ulp");
    CHECK(n > 1400);
  }
}

TEST_CASE("force_of_root_radius equals force_of_radius (PD08 eq. 4.13 in s = sqrt(a))") {
  const Jkr j = pd08(0.3e-6);
  const JkrCurve c = JkrCurve::of(j);
  double worst = 0;
  for (double x = x_rupture(); x < 30.0; x *= 1.02) {
    const double a = x * j.a0;
    const double F = force_of_radius(a, j.a0, j.Fc);
    const double F2 = c.force(std::sqrt(a));
    // relative to the larger term (F = 0 at x = 1)
    worst = std::max(worst, std::abs(F2 - F) / (4.0 * j.Fc * std::max(x * x * x, x * std::sqrt(x))));
  }
  CHECK_MESSAGE(worst <= 8.0 * std::numeric_limits<double>::epsilon(), "worst " << worst);
  CHECK_REL(c.force(std::sqrt(j.a0 * x_snap_in())), -8.0 / 9.0 * j.Fc, 1e-14);
}

TEST_CASE("Jkr::stiffness: k(delta0) = k_n = (6/5) E* a0 (PD08 eq. 4.25), and the central difference of F elsewhere") {
  const contact::Jkr j = contact::Jkr::make(0.025, 0.3e-6, 3.4e10);
  CHECK(std::abs(j.stiffness(j.delta0) / j.k_n - 1.0) < 1e-12);
  for (double d : {-0.9 * j.delta_c, -0.5 * j.delta_c, 0.0, 0.5 * j.delta0, 2.0 * j.delta0, 5.0 * j.delta0}) {
    const double h = 1e-5 * j.delta_c;
    const double fd = (j.force(d + h) - j.force(d - h)) / (2 * h);
    CHECK(std::abs(j.stiffness(d) / fd - 1.0) < 1e-6);  // the central difference's own error is O(h^2)
  }
}
