// The LAMMPS-2021-equivalent sub-models (nbody/models_lammps.hpp): thresholds, the undamped sticking
// velocity, and the load-dependent Coulomb caps of sliding, rolling and twisting. The side-by-side runs
// against the real lmp are in tests/lammps/test_engine_vs_lammps.cpp.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "dustcake/contact/pair.hpp"
#include "dustcake/contact/sticking.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/lammps/mapping.hpp"
#include "dustcake/experiments/chain.hpp"
#include "dustcake/experiments/collide.hpp"
#include "dustcake/experiments/vibrate.hpp"
#include "dustcake/nbody/models.hpp"
#include "dustcake/nbody/registry.hpp"
#include "support/approx.hpp"

using namespace dustcake;
using namespace dustcake::nbody;
using namespace dustcake::experiments;
using Eigen::Vector3d;

namespace {
const double r0 = 0.6e-6;

ModelConfig lammps_config() {
  ModelConfig c;
  apply_preset("lammps-2021", c);
  return c;
}

contact::PairProperties silica_pair() {
  return contact::pair_properties(find_material("silica-pd08"), r0, contact::Geometry::sphere_sphere);
}

// The LAMMPS cycle energy from the JKR energy of PD08 eq. 4.16 (contact::elastic_energy): formed at delta = 0
// (a = a0 (2/3)^(2/3)), broken at F = -Fc (a = a0 4^(-1/3)).
double cycle_energy_from_contact(const contact::Jkr& j) {
  return contact::elastic_energy(j.a0 * contact::x_max_tension(), j.a0, j.R, j.Fc) -
         contact::elastic_energy(j.a0 * contact::x_snap_in(), j.a0, j.R, j.Fc);
}
}  // namespace

TEST_CASE("lammps-2021 preset: keywords, and an unknown preset is an InputError") {
  const ModelConfig c = lammps_config();
  CHECK(c[nbody::Kind::normal] == "jkr/lammps-2021");
  CHECK(c[nbody::Kind::damping] == "pd08");
  CHECK(c[nbody::Kind::rolling] == "sds");
  CHECK(c[nbody::Kind::sliding] == "linear_history");
  CHECK(c[nbody::Kind::twisting] == "sds");
  CHECK(c[nbody::Kind::asperity] == "none");
  ModelConfig d;
  CHECK_THROWS_AS(apply_preset("lammps-2023", d), InputError);
  CHECK_NOTHROW(ContactModel{c});
}

TEST_CASE("jkr/lammps-2021: strict formation at delta > 0, rupture at -delta_p where F = -Fc") {
  ModelConfig cfg = lammps_config();
  ContactModel cm(cfg);
  const auto p = silica_pair();
  const int pt = cm.add_pair_type(p);
  const auto& nm = cm.normal();
  const auto& j = p.jkr;
  // docs/lammps.md (rupture at the pull-off point): delta_p = a_p^2/(3R), a_p = (9 pi gamma R^2/(4 E*))^(1/3).
  const double a_p = std::cbrt(9.0 * std::numbers::pi * j.gamma * j.R * j.R / (4.0 * j.E_star));
  CHECK_REL(-nm.rupture_overlap(pt), a_p * a_p / (3.0 * j.R), 1e-12);
  CHECK_REL(-nm.rupture_overlap(pt), lammps::map_pair(find_material("silica-pd08"), r0,
                                                      find_material("silica-pd08"), r0).delta_pulloff, 1e-14);
  double a = 0, F = 0;
  nm.evaluate(pt, nm.rupture_overlap(pt), a, F);
  CHECK_REL(F, -j.Fc, 1e-10);
  CHECK_REL(a, a_p, 1e-10);
  CHECK(nm.onset_overlap(pt) > 0.0);       // exactly touching forms no contact ...
  CHECK(nm.onset_overlap(pt) < 1e-300);    // ... anything inside does
  nm.evaluate(pt, nm.onset_overlap(pt), a, F);
  CHECK_REL(F, -8.0 / 9.0 * j.Fc, 1e-10);  // snap onto F = -(8/9) Fc
}

TEST_CASE("jkr/lammps-2021: the engine's undamped head-on sticking velocity is sqrt(2 E_cycle,LAMMPS / mu)") {
  const auto p = silica_pair();
  const double E_cycle = cycle_energy_from_contact(p.jkr);
  CHECK_PRINTED(E_cycle / (p.jkr.Fc * p.jkr.delta_c), 0.46201, 5);  // docs/lammps.md
  const double v_s = contact::v_crit_energy(E_cycle, p.mu);
  CollideSetup s;
  s.material = find_material("silica-pd08");
  s.radius = r0;
  s.model = lammps_config();
  s.model[nbody::Kind::damping] = "none";
  CHECK_REL(predicted_critical_velocity(s), v_s, 1e-12);
  const double prec = 1e-3;
  const auto vc = find_critical_velocity(s, 0.7 * v_s, 1.4 * v_s, prec);
  INFO("v_s = " << v_s << " m/s, bracket " << vc.v_stick << " .. " << vc.v_bounce);
  // The bisection bracket (prec) plus the engine's event resolution, exact in energy up to the Verlet error
  // ~ (dt/T)^2 = 4e-4 at T/50 (docs/validation.md: converged to 1e-3).
  CHECK(vc.v_stick <= v_s * (1.0 + 1e-3));
  CHECK(vc.v_bounce >= v_s * (1.0 - 1e-3));
  CHECK_REL(vc.v_crit, v_s, prec + 1e-3);
  // bounce: 1/2 mu v_out^2 = 1/2 mu v^2 - E_cycle
  const double v = 2.0 * v_s;
  const auto r = simulate_collision(s, v);
  REQUIRE_FALSE(r.stuck);
  CHECK_REL(r.restitution, std::sqrt(1.0 - 0.25), 1e-3);
}

TEST_CASE("lammps-2021 tangential caps: mu |F_ne + 2 Fc| at three loads, elastic below") {
  ContactModel cm(lammps_config());
  const auto p = silica_pair();
  const int pt = cm.add_pair_type(p);
  const auto mu = contact::coulomb_coefficients(p);
  const double Fc = p.jkr.Fc, R = p.jkr.R;
  ContactGeometry g;
  g.r1 = g.r2 = r0;
  g.n = Vector3d::UnitX();
  g.d = 2.0 * r0 - p.jkr.delta0;
  g.x1 = Vector3d::Zero();
  g.wall_point = Vector3d::Zero();
  g.w1 = g.w2 = g.v1 = g.v2 = Vector3d::Zero();
  const double dt = 1e-9;
  for (const double fn : {0.0, -0.5 * Fc, 1.0 * Fc}) {
    CAPTURE(fn / Fc);
    g.fn = fn;
    const double Fncrit = std::abs(fn + 2.0 * Fc);
    SUBCASE("sliding") {
      ContactState s;
      cm.init_contact(s);
      ContactGeometry gs = g;
      gs.v1 = Vector3d(0, 1e-3, 0);  // i's contact point moves +y relative to j: xi = 1e-12 m, elastic
      cm.sliding().advance(gs, s, dt);
      CHECK(cm.sliding().plastic_update(pt, gs, s) == 0.0);
      TangentialResult t;
      cm.sliding().compute(pt, gs, s, t);
      CHECK_REL(t.F1.y(), -p.k_s * 1e-12, 1e-12);
      gs.v1 = Vector3d(0, 1.0, 0);  // now far beyond the cap
      cm.sliding().advance(gs, s, dt);
      const double x = 1e-9 + 1e-12, xc = mu.mu_s * Fncrit / p.k_s;
      const double diss = cm.sliding().plastic_update(pt, gs, s);
      CHECK_REL(diss, p.k_s * xc * (x - xc), 1e-9);
      TangentialResult t2;
      cm.sliding().compute(pt, gs, s, t2);
      CHECK_REL(t2.F1.norm(), mu.mu_s * Fncrit, 1e-12);
      CHECK(t2.F1.y() < 0.0);
      CHECK(test::abs_small(t2.F1.x(), 1e-15 * Fc));  // in the tangent plane
      // torque l (n x F) with lever l = R - delta/2 on both grains
      const double l = r0 - 0.5 * p.jkr.delta0;
      CHECK_REL(t2.M1.z(), -l * mu.mu_s * Fncrit, 1e-12);
      CHECK_REL(t2.M2.z(), t2.M1.z(), 1e-12);
    }
    SUBCASE("rolling") {
      ContactState s;
      cm.init_contact(s);
      ContactGeometry gr = g;
      gr.w1 = Vector3d(0, 0, 1e8);  // relrot along z: xi_r = R (w x n_L) dt = R w dt along +y
      cm.rolling().advance(gr, s, dt);
      const double x = R * 1e8 * dt;
      const double xc = mu.mu_roll * Fncrit / p.k_r;
      REQUIRE(x > xc);
      CHECK_REL(cm.rolling().plastic_update(pt, gr, s), p.k_r * xc * (x - xc), 1e-9);
      TangentialResult t;
      cm.rolling().compute(pt, gr, s, t);
      // |M| = R_eff |F_r| = R_eff mu_roll F_ncrit, opposing the relative rotation, equal and opposite
      CHECK_REL(t.M1.norm(), R * mu.mu_roll * Fncrit, 1e-12);
      CHECK(t.M1.z() < 0.0);
      CHECK_REL(t.M2.z(), -t.M1.z(), 1e-14);
    }
    SUBCASE("twisting") {
      ContactState s;
      cm.init_contact(s);
      ContactGeometry gt = g;
      gt.w1 = Vector3d(1e8, 0, 0);  // spin about n
      cm.twisting().advance(gt, s, dt);
      const double x = 1e8 * dt;
      const double xc = mu.mu_twist * Fncrit / p.k_t;
      REQUIRE(x > xc);
      CHECK_REL(cm.twisting().plastic_update(pt, gt, s), p.k_t * xc * (x - xc), 1e-9);
      TangentialResult t;
      cm.twisting().compute(pt, gt, s, t);
      CHECK_REL(t.M1.norm(), mu.mu_twist * Fncrit, 1e-12);
      CHECK(t.M1.x() < 0.0);  // opposes w1
      CHECK_REL(t.M2.x(), -t.M1.x(), 1e-14);
    }
  }
}

TEST_CASE("lammps-2021 history: projected into the new tangent plane and rescaled to its length") {
  ContactModel cm(lammps_config());
  const auto p = silica_pair();
  cm.add_pair_type(p);
  ContactState s;
  cm.init_contact(s);
  ContactGeometry g;
  g.r1 = g.r2 = r0;
  g.n = Vector3d::UnitX();
  g.d = 2.0 * r0 - p.jkr.delta0;
  g.w1 = g.w2 = g.v1 = g.v2 = Vector3d::Zero();
  g.v1 = Vector3d(0, 1e-3, 0);
  cm.sliding().advance(g, s, 1e-9);  // xi = 1e-12 y
  g.v1.setZero();
  const double th = 0.1;
  g.n = Vector3d(std::cos(th), std::sin(th), 0);  // the pair turned by 0.1 rad about z
  cm.sliding().advance(g, s, 1e-9);
  TangentialResult t;
  cm.sliding().compute(0, g, s, t);
  CHECK_REL(t.F1.norm(), p.k_s * 1e-12, 1e-12);  // length kept
  CHECK(test::abs_small(t.F1.dot(g.n), 1e-12 * t.F1.norm()));
}
