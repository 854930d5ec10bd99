// Validation (label validation): the periodic-box compression of a 1000-grain RBD cake of the table campaign at
// the campaign's own strain rate, the embedded engine against LAMMPS with pair_style dustcake on 1 and 2 ranks,
// over a longer run than the default suite's check (tests/lammps_pkg/test_periodic_compression.cpp); the bound is
// 10 x the growth of a one-ulp perturbation of the embedded run (tests/lammps_pkg/periodic_compression.hpp).
#include <doctest/doctest.h>

#include "lammps_pkg/periodic_compression.hpp"
#include "lammps_pkg/pkg_run.hpp"

using namespace dustcake;

TEST_CASE("validation: pair dustcake vs engine, periodic-box compression of a 1000-grain cake, 8000 steps") {
  DUSTCAKE_REQUIRE_PKG_LMP(lmp);
  test::run_periodic_compression_check(lmp, 1000, 40, 200, 1.0);
}
