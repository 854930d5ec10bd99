// Wada07 pointer updates for grains of unequal radii (a cake grain on a PD08 wall grain, polydisperse
// aggregates): a rolling slip must leave the sliding displacement r1 n1 - r2 n2 unchanged and a sliding slip
// the rolling displacement R (n1 + n2), else spring energy appears from nowhere. Before this was fixed, a
// 0.6 um grain carried by a 1 mm wall grain translating at 0.1 m/s was shot off at 228 m/s (docs/validation.md,
// "Wall grains: the pointer-update bug").
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "dustcake/contact/pair.hpp"
#include "dustcake/nbody/models.hpp"
#include "dustcake/nbody/system.hpp"
#include "support/approx.hpp"

using namespace dustcake;
using namespace dustcake::nbody;
using Eigen::Vector3d;

namespace {
const double r0 = 0.6e-6;

Vector3d unit_normal(std::mt19937_64& rng) {
  std::normal_distribution<double> N(0.0, 1.0);
  return Vector3d(N(rng), N(rng), N(rng)).normalized();
}
ContactGeometry geometry(double r1, double r2, const Vector3d& n, double delta) {
  ContactGeometry g;
  g.x1.setZero();
  g.r1 = r1;
  g.r2 = r2;
  g.n = n;
  g.d = r1 + r2 - delta;
  g.w1.setZero();
  g.w2.setZero();
  g.wall_point.setZero();
  return g;
}
}  // namespace

TEST_CASE("unequal radii: a rolling slip keeps the sliding spring, a sliding slip keeps the rolling spring") {
  const Material m = find_material("silica-pd08");
  std::mt19937_64 rng(11);
  for (double ratio : {1.0, 3.0, 166.7, 1667.0}) {
    const double r2 = ratio * r0;
    const auto p = contact::pair_properties(m, r0, m, r2);
    RollingWada roll;
    SlidingWada slide;
    roll.precompute(0, p);
    slide.precompute(0, p);
    for (int trial = 0; trial < 4; ++trial) {
      const Vector3d n = unit_normal(rng);
      const ContactGeometry g = geometry(r0, r2, n, p.jkr.delta0);
      // Pointers n1 = n + a1 t, n2 = -n + a2 t (t a tangent): xi = R (a1 + a2) t, zeta = (r1 a1 - r2 a2) t.
      // Rolling beyond its threshold with the sliding spring elastic: a1 = a2 = 2.5 xi_roll / R.
      const Vector3d t = (unit_normal(rng).cross(n)).normalized();
      ContactState s;
      const double ar = 2.5 * p.xi_roll / p.jkr.R;
      s.n1 = (n + ar * t).normalized();
      s.n2 = (-n + ar * t).normalized();
      const Vector3d zeta_before = slide.displacement(g, s);
      const double excess = roll.displacement(0, s).norm() - p.xi_roll;
      REQUIRE(excess > p.xi_roll);
      roll.plastic_update(0, g, s);
      CHECK_REL(roll.displacement(0, s).norm(), p.xi_roll, 1e-9);
      // The sliding displacement changes only at second order in the pointer rotations (renormalisation of
      // n_i - excess/r_i): |d zeta| <= excess^2 / r1. (The symmetric Wada07 update changed it at first order,
      // by (r2 - r1) excess / (2R) ~ (1 + r2/r1) excess / 2, i.e. 2 excess at r2 = 3 r1 and 800 excess at
      // r2 = 1667 r1.)
      const double dzeta = (slide.displacement(g, s) - zeta_before).norm();
      INFO("ratio " << ratio << " d zeta = " << dzeta << " m, excess = " << excess << " m");
      CHECK(dzeta <= excess * excess / r0);
      CHECK(std::abs(s.n1.norm() - 1.0) < 1e-14);
      CHECK(std::abs(s.n2.norm() - 1.0) < 1e-14);

      // Sliding beyond its threshold with no rolling displacement: a1 = -a2 = 3 xi_slide / (r1 + r2).
      ContactState q;
      const double as = 3.0 * p.xi_slide / (r0 + r2);
      q.n1 = (n + as * t).normalized();
      q.n2 = (-n - as * t).normalized();
      const Vector3d xi_before = roll.displacement(0, q);
      const double excess_s = slide.displacement(g, q).norm() - p.xi_slide;
      REQUIRE(excess_s > p.xi_slide);
      slide.plastic_update(0, g, q);
      CHECK_REL(slide.displacement(g, q).norm(), p.xi_slide, 1e-9);
      // Same bound for the rolling displacement (the old 0.5 excess / r_i shifts changed it by
      // R excess (1/r1 - 1/r2) / 2, first order).
      const double dxi = (roll.displacement(0, q) - xi_before).norm();
      INFO("ratio " << ratio << " d xi = " << dxi << " m, excess = " << excess_s << " m");
      CHECK(dxi <= excess_s * excess_s / r0);
    }
  }
}

TEST_CASE("unequal radii: a grain carried by a translating wall grain gains no energy") {
  // A 0.6 um grain at rest in equilibrium contact on top of a prescribed wall grain of radius R that moves
  // sideways at v = 0.1 m/s; all Wada springs, no damping. The sliding spring drags the grain: an undamped
  // drag from rest gives speeds in [0, 2v]; the energy balance (kinetic + elastic + dissipated - work of the
  // wall) must stay at its initial value to the Verlet error, a small fraction of the grain's kinetic energy.
  const double v = 0.1;
  for (double R : {1e-4, 1e-3}) {
    aggregate::Aggregate a;
    const Material m = find_material("silica-pd08");
    const auto pp = contact::pair_properties(m, r0, m, R);
    a.position = {Vector3d(0, 0, -R), Vector3d(0, 0, r0 - pp.jkr.delta0)};
    a.radius = {R, r0};
    a.material = {0, 0};
    a.materials = {"silica-pd08"};
    a.contacts = {{0, 1}};
    EngineOptions opt;  // damping none, rolling/sliding/twisting wada
    System s(a, opt);
    s.set_prescribed(0, Vector3d(v, 0, 0));
    const double b0 = s.energies().balance();
    double vmax = 0, kmax = 0, drift = 0;
    for (int k = 0; k < 60000; ++k) {
      s.step();
      vmax = std::max(vmax, s.velocities()[1].norm());
      const auto e = s.energies();
      kmax = std::max(kmax, e.kinetic());
      drift = std::max(drift, std::abs(e.balance() - b0));
    }
    INFO("R = " << R << " vmax = " << vmax << " kmax = " << kmax << " drift = " << drift);
    CHECK(s.contacts().size() == 1);
    CHECK(vmax < 2.0 * v * 1.05);
    CHECK(vmax > 1.0 * v);  // it is dragged along
    CHECK(drift < 0.05 * kmax);
  }
}
