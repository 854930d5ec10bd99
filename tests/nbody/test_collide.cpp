// Two-body collisions: measured critical sticking velocity against the closed-form energy criteria.
#include <doctest/doctest.h>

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
