// Validation (label validation): the forks of the live state on LAMMPS against the embedded engine's, from the
// periodic-box compression of a 250-grain RBD cake of the quick campaign (tests/lammps_pkg/live_forks.hpp: LAMMPS
// within 10 x a one-ulp control of the engine, record by record). Longer than the default suite's 100-grain check:
// 15 samples of 200 steps at 5 x the campaign's strain rate to the probe (phi 0.095), the forks at 2 x it to 2e-3
// strain (the tension 640 steps), the moduli at amplitude 1e-4 (297 steps in all); ~20 s.
#include <doctest/doctest.h>

#include "lammps_pkg/live_forks.hpp"
#include "lammps_pkg/pkg_run.hpp"

using namespace dustcake;

TEST_CASE("validation: pair dustcake vs engine, the live forks of a 250-grain cake") {
  DUSTCAKE_REQUIRE_PKG_LMP(lmp);
  test::run_live_fork_check(lmp, 250, 200, 5.0, 15, 2e-3, 1e-4, 2.0);
}
