// Two-body collisions: measured critical sticking velocity against the closed-form energy criteria.
#include <doctest/doctest.h>

#include <algorithm>

#include "dustcake/contact/pair.hpp"
#include "dustcake/contact/sticking.hpp"
#include "dustcake/nbody/system.hpp"
#include "dustcake/experiments/chain.hpp"
#include "dustcake/experiments/collide.hpp"
#include "dustcake/experiments/vibrate.hpp"
#include "support/approx.hpp"

using namespace dustcake;
using namespace dustcake::nbody;
using namespace dustcake::experiments;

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

namespace {
// Head-on impact of two unequal grains in the centre-of-mass frame, directly on the System; true = stuck.
bool unequal_impact_sticks(const dustcake::Material& m, double r1, double r2, double v) {
  aggregate::Aggregate a;
  a.position = {Eigen::Vector3d(-20 * r1, 0, 0), Eigen::Vector3d(20 * r2, 0, 0)};
  a.radius = {r1, r2};
  a.material = {0, 0};
  a.materials = {m.name};
  EngineOptions o;
  o.model = ModelConfig{};
  System sys(a, {m}, o);
  sys.refresh_forces();
  const double m1 = sys.mass(0), m2 = sys.mass(1), gap = v * sys.dt() * 2.5;
  sys.set_position(0, Eigen::Vector3d(-(r1 + gap / 2), 0, 0));
  sys.set_position(1, Eigen::Vector3d(r2 + gap / 2, 0, 0));
  sys.set_velocity(0, Eigen::Vector3d(v * m2 / (m1 + m2), 0, 0));
  sys.set_velocity(1, Eigen::Vector3d(-v * m1 / (m1 + m2), 0, 0));
  const double T = dustcake::contact::pair_properties(m, r1, m, r2).period;
  while (sys.time() < 12 * T) {
    sys.step();
    if (sys.events().ruptures > 0) return false;
  }
  REQUIRE(sys.events().onsets == 1);
  return true;
}
}  // namespace

TEST_CASE("collide: unequal radii (0.6 on 0.3 um) stick below and bounce above sqrt(2 dE_cycle/mu)") {
  const auto m = find_material("silica-pd08");
  const auto p = dustcake::contact::pair_properties(m, 0.6e-6, m, 0.3e-6);  // R = 0.2 um, mu = m1 m2/(m1 + m2)
  const double vc = dustcake::contact::v_crit_energy(p.E_cycle, p.mu);
  CHECK(unequal_impact_sticks(m, 0.6e-6, 0.3e-6, 0.995 * vc));
  CHECK_FALSE(unequal_impact_sticks(m, 0.6e-6, 0.3e-6, 1.005 * vc));
}

TEST_CASE("collide: oblique equal spheres slide, spin both grains alike and keep the balance") {
  CollideSetup s;
  s.material = find_material("silica-pd08");
  s.radius = 0.6e-6;
  s.model = ModelConfig{};
  s.impact_parameter = 0.6e-6;  // 30 degrees
  const auto r = simulate_collision(s, 1.0);
  CHECK_FALSE(r.stuck);
  CHECK(r.final_energies.dissipated.sliding > 0);
  CHECK(r.final_energies.kinetic_rotational > 0);
  CHECK(r.energy_balance_error < 2e-3);
}
