// `compress` between wall grains (open boundaries) with pair_style dustcake against the embedded engine: the
// same sample steps, the same stop, the samples within the round-off growth of a one-ulp control
// (tests/lammps_pkg/walls_compression.hpp).
#include <doctest/doctest.h>

#include "lammps_pkg/pkg_run.hpp"
#include "lammps_pkg/walls_compression.hpp"

TEST_CASE("pair dustcake vs engine: compression between wall grains of a 60-grain BPCA cake") {
  DUSTCAKE_REQUIRE_PKG_LMP(lmp);
  dustcake::test::run_walls_compression_check(lmp, 60, 1.0, 3e5, 0.3);
}
