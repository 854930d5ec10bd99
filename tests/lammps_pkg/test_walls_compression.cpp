// `compress` between wall grains and between flat walls (open boundaries) with pair_style dustcake against the embedded engine: the
// same sample steps, the same stop, the samples within the round-off growth of a one-ulp control
// (tests/lammps_pkg/walls_compression.hpp).
#include <doctest/doctest.h>

#include "lammps_pkg/pkg_run.hpp"
#include "lammps_pkg/walls_compression.hpp"

TEST_CASE("pair dustcake vs engine: compression between wall grains of a 60-grain BPCA cake") {
  DUSTCAKE_REQUIRE_PKG_LMP(lmp);
  dustcake::test::run_walls_compression_check(lmp, 60, 1.0, 3e5, 0.3);
}

// Flat walls (fix wall/dustcake) at 0.2 m/s, the walls 1 nm clear of the cake, the curve from the first step: at
// 1 m/s (near v_crit onto a flat, 1.2 m/s) the one-ulp control parts by order one within 5e3 steps (a wall contact
// at another step), so no bound; at 0.2 m/s it stays at ~1e-9 over 24140 steps.
TEST_CASE("pair dustcake vs engine: compression between flat walls of a 60-grain BPCA cake") {
  DUSTCAKE_REQUIRE_PKG_LMP(lmp);
  dustcake::test::run_walls_compression_check(lmp, 60, 0.2, 3e5, 0.05, dustcake::experiments::WallKind::flat, 0, 1e-9);
}
