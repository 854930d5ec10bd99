// The forks of the live state on LAMMPS (restarts of the compression with fix dustcake/resume) against the embedded
// engine's forks from the same compression, bounded by a one-ulp control (tests/lammps_pkg/live_forks.hpp).
#include <doctest/doctest.h>

#include "lammps_pkg/live_forks.hpp"
#include "lammps_pkg/pkg_run.hpp"

using namespace dustcake;

TEST_CASE("pair dustcake vs engine: the live forks of a periodic-box compression of a 100-grain cake") {
  DUSTCAKE_REQUIRE_PKG_LMP(lmp);
  // 6 samples of 40 steps at 20x the campaign's strain rate to the probe; the forks at the compression's rate, to
  // 2e-3 strain (320 steps; the expansion 1280, the moduli 5e-4: 80 steps).
  test::run_live_fork_check(lmp, 100, 40, 20.0, 6, 2e-3, 5e-4, 1.0);
}

TEST_CASE("pair dustcake vs engine: the live moduli's ramp and hold on a 100-grain cake (the held plateau)") {
  DUSTCAKE_REQUIRE_PKG_LMP(lmp);
  // As above, the moduli held 48 steps (6 samples of 8 steps: the plateau the last 3) after their 80-step ramp to 5e-4.
  const double dt = experiments::engine_timestep(tables::campaign_aggregate("rbd", "silica-pd08", 0.6e-6, 100, 1),
                                                 nbody::preset_for("default", find_material("silica-pd08")),
                                                 experiments::IsotropicSetup{}.dt_fraction,
                                                 {find_material("silica-pd08")});
  test::run_live_fork_check(lmp, 100, 40, 20.0, 6, 2e-3, 5e-4, 1.0, 48 * dt);
}
