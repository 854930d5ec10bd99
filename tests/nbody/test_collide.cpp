// Two-body collisions: measured critical sticking velocity against the closed-form energy criteria.
#include <doctest/doctest.h>

#include <algorithm>

#include "dustcake/contact/pair.hpp"
#include "dustcake/nbody/experiments.hpp"
#include "support/approx.hpp"

using namespace dustcake;
using namespace dustcake::nbody;

TEST_CASE("collide: undamped JKR, equal spheres, v_crit = sqrt(2 dE_cycle/mu) = 0.1326 m/s") {
  CollideSetup s;
  s.material = find_material("silica-pd08");
  s.radius = 0.6e-6;
  s.target = Target::sphere;
  const auto vc = find_critical_velocity(s, 0.1, 0.2, 1e-4);
  MESSAGE("v_crit = " << vc.v_crit << " after " << vc.simulations << " collisions");
  CHECK_REL(vc.v_crit, predicted_critical_velocity(s), 2e-3);
  CHECK_REL(predicted_critical_velocity(s), 0.1326, 5e-4);
}

TEST_CASE("collide: flat wall 0.1488 m/s, and a PD08 wall grain (R = 0.5964 um) within 0.6 % of it") {
  CollideSetup s;
  s.material = find_material("silica-pd08");
  s.radius = 0.6e-6;
  s.target = Target::flat;
  s.model = ModelConfig{};  // springs on: a head-on impact does not load them
  const auto flat = find_critical_velocity(s, 0.1, 0.2, 1e-4);
  CHECK_REL(flat.v_crit, predicted_critical_velocity(s), 1e-3);
  CHECK_REL(predicted_critical_velocity(s), 0.1488, 5e-4);
  s.target = Target::wall_grain;
  const auto wg = find_critical_velocity(s, 0.1, 0.2, 1e-4);
  CHECK_REL(collision_pair(s).jkr.R, 0.5964e-6, 1e-3);
  CHECK_REL(wg.v_crit, predicted_critical_velocity(s), 1e-3);
  CHECK_REL(wg.v_crit, flat.v_crit, 6e-3);
}

TEST_CASE("collide: the verdict does not depend on where in the step the surfaces touch") {
  CollideSetup s;
  s.material = find_material("silica-pd08");
  s.radius = 0.6e-6;
  s.dt_fraction = 1.0 / 20;  // a coarse step
  double lo = 1, hi = 0;
  for (double ph : {0.0, 0.25, 0.5, 0.75, 0.99}) {
    s.phase = ph;
    const double v = find_critical_velocity(s, 0.1, 0.2, 1e-4).v_crit;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  // Resolved events: phase spread < 0.5 % at T/20 (an unresolved scheme spreads by 20 %: docs/validation.md).
  CHECK((hi - lo) / lo < 5e-3);
  CHECK_REL(0.5 * (lo + hi), predicted_critical_velocity(s), 1e-2);
}
