// v_crit against the time step (experiments/vcrit_scan.*): the convergence rule on synthetic sequences, and a
// coarse scan on the embedded engine against the bisection of `dustcake collide` (critical_velocity at its
// default step T_min/50). The same scan on stock LAMMPS: tests/validation/test_vcrit_scan_validation.cpp.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "dustcake/core/error.hpp"
#include "dustcake/experiments/collide.hpp"
#include "dustcake/experiments/embedded.hpp"
#include "dustcake/experiments/vcrit_scan.hpp"
#include "support/approx.hpp"

using namespace dustcake;
using namespace dustcake::experiments;

TEST_CASE("vcrit scan: the converged step is the largest whose value and every finer one's are in the band") {
  const double nan = std::nan("");
  // Coarse to fine; the finest 0.1330. 0.1335 is 0.38 % off, 0.135 1.5 %: the converged step is index 2.
  CHECK(converged_step_index({0.20, 0.15, 0.1335, 0.1332, 0.1330}, 0.01) == 2);
  // A tighter band moves it to the finer side: 0.1332 is 0.15 % off, 0.1335 0.38 %.
  CHECK(converged_step_index({0.20, 0.15, 0.1335, 0.1332, 0.1330}, 0.002) == 3);
  // A coarse value inside the band by chance does not count when a finer one lies outside it.
  CHECK(converged_step_index({0.1331, 0.15, 0.1332, 0.1330}, 0.01) == 2);
  // Every value in the band: the coarsest step.
  CHECK(converged_step_index({0.1329, 0.1331, 0.1330}, 0.01) == 0);
  // A failed bisection (NaN) stops the walk; a failed finest step leaves nothing to converge to.
  CHECK(converged_step_index({0.1330, nan, 0.1331, 0.1330}, 0.01) == 2);
  CHECK(converged_step_index({0.1330, 0.1331, nan}, 0.01) == -1);
  // One step: it is its own reference.
  CHECK(converged_step_index({0.1330}, 0.01) == 0);
  CHECK_THROWS_AS(converged_step_index({}, 0.01), InputError);
  CHECK_THROWS_AS(converged_step_index({0.1, 0.1}, 0.0), InputError);
  CHECK_THROWS_AS(converged_step_index({0.1, 0.1}, 0.6), InputError);
}

TEST_CASE("vcrit scan: a coarse scan on the embedded engine converges to collide's bisection within the tolerance") {
  for (const std::string preset : {"default", "lammps-2021"}) {
    CAPTURE(preset);
    CollideSetup s;
    s.material = find_material("silica-pd08");
    s.radius = 0.6e-6;
    s.target = Target::sphere;
    s.model = nbody::preset_for(preset, s.material);
    const double tol = 0.01, prec = 0.0025;
    EmbeddedEngine engine;
    int calls = 0;
    const StepScan scan = scan_critical_velocity(engine, s, {5, 10, 20, 50}, tol, prec, [&](const StepPoint&) { ++calls; });
    CHECK(calls == 4);
    REQUIRE(scan.points.size() == 4);
    CHECK(scan.engine == "embedded");
    for (const auto& p : scan.points) {
      CAPTURE(p.n);
      REQUIRE(p.ok);
      CHECK_REL(p.dt * p.n, scan.t_min, 1e-12);
      CHECK(p.steps > 0);
      CHECK(p.vc.simulations >= 3);
      CHECK((p.vc.v_bounce - p.vc.v_stick) <= prec * p.vc.v_crit);
    }
    const StepPoint* c = scan.converged_point();
    REQUIRE(c != nullptr);
    // `dustcake collide`'s bisection: critical_velocity at the default step T_min/50, to 1e-3.
    CollideSetup ref = s;
    ref.dt_fraction = 1.0 / 50.0;
    const double v_ref = critical_velocity(engine, ref, 1e-3).v_crit;
    MESSAGE(preset << ": converged at n = " << c->n << ", v_crit " << c->vc.v_crit << " m/s; collide " << v_ref);
    CHECK_REL(c->vc.v_crit, v_ref, tol);
    CHECK_REL(scan.points.back().vc.v_crit, v_ref, tol);
  }
  CollideSetup s;
  s.material = find_material("silica-pd08");
  s.radius = 0.6e-6;
  EmbeddedEngine engine;
  CHECK_THROWS_AS(scan_critical_velocity(engine, s, {2, 10}, 0.01, 0.0025), InputError);   // dt > T_min/3
  CHECK_THROWS_AS(scan_critical_velocity(engine, s, {20, 10}, 0.01, 0.0025), InputError);  // not increasing
  CHECK_THROWS_AS(scan_critical_velocity(engine, s, {}, 0.01, 0.0025), InputError);
  CHECK_THROWS_AS(scan_critical_velocity(engine, s, {10, 20}, 0.01, 0.0), InputError);  // no bisection precision
}
