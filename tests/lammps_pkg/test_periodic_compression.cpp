// The periodic-box compression (compress --periodic, the table campaign) of a 1000-grain RBD cake of the table
// campaign, run by the embedded engine and by LAMMPS with pair_style dustcake through the same LammpsEngine code
// (lammps::run_isotropic with RunOptions::package: the deck `--engine lammps` writes), 1 and 2 ranks.
// Grains with several contacts sum their forces in another order in the two codes, so the runs agree to
// round-off that grows over the run, not bit for bit. The bound is measured, not chosen: a control run of the
// embedded engine from the same cake with every coordinate moved by one ulp shows how fast round-off grows in
// this run; LAMMPS must stay within 10 x that growth (and within 1e-12 where the control stays below).
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>

#include "dustcake/experiments/embedded.hpp"
#include "dustcake/lammps/experiments.hpp"
#include "dustcake/tables/build.hpp"
#include "dustcake/tables/initial.hpp"
#include "lammps_pkg/pkg_run.hpp"
#include "lammps_pkg/periodic_compression.hpp"

using namespace dustcake;

TEST_CASE("pair dustcake vs engine: periodic-box compression of a 1000-grain cake, 1 and 2 ranks") {
  DUSTCAKE_REQUIRE_PKG_LMP(lmp);
  // 25 samples of 40 steps at 20x the campaign's strain rate: the cake is squeezed by ~0.9 % of its edge,
  // contacts form and break (the first restructuring of the campaign's run).
  test::run_periodic_compression_check(lmp, 1000, 25, 40, 20.0);
}
