// Long aggregate runs (label "validation", `ctest -L validation`): fractal dimensions and filling factors at
// sizes where the finite-size effects of the unit tests are smaller, averaged over seeds.
#include <doctest/doctest.h>

#include <cmath>

#include "dustcake/aggregate/builders.hpp"
#include "dustcake/aggregate/stats.hpp"

using namespace dustcake::aggregate;

namespace {
Stats stats_of(Kind k, std::size_t n, std::uint64_t seed, bool periodic = false, std::size_t fit_min = 16, double width = 0) {
  BuildOptions o;
  o.kind = k;
  o.grains = n;
  o.seed = seed;
  o.periodic = periodic;
  o.substrate_width = width;
  StatsOptions so;
  so.fit_n_min = fit_min;
  return compute_stats(build(o), so);
}
}  // namespace

TEST_CASE("validation aggregate: BCCA of 2^15 grains, 8 seeds: D = 1.88 +- 0.05") {
  // Seed-to-seed sigma ~ 0.06 at 2^14 (docs/aggregates.md), so the 8-seed mean has sigma ~ 0.02.
  double sum = 0;
  for (std::uint64_t s = 1; s <= 8; ++s) sum += stats_of(Kind::bcca, 32768, s).fractal_dimension;
  const double D = sum / 8;
  MESSAGE("BCCA mean D = " << D);
  CHECK(D > 1.82);
  CHECK(D < 1.96);
}

TEST_CASE("validation aggregate: BPCA of 2e5 grains: D from N >= 1024 is 2.92-3.02 (measured 2.947)") {
  // The density still falls outwards at 2e5 grains (docs/aggregates.md), so the effective D stays below 3.
  const auto st = stats_of(Kind::bpca, 200000, 1, false, 1024);
  MESSAGE("BPCA D = " << st.fractal_dimension << ", phi(R_c) = " << st.filling_factor);
  CHECK(st.fractal_dimension > 2.92);
  CHECK(st.fractal_dimension < 3.02);
}

TEST_CASE("validation aggregate: RBD on a 120 r0 periodic substrate: bulk phi = 0.15 +- 0.005") {
  for (std::uint64_t s : {1, 2}) {
    const auto st = stats_of(Kind::rbd, 300000, s, true, 16, 72e-6);
    MESSAGE("RBD bulk phi = " << st.filling_factor);
    CHECK(std::abs(st.filling_factor - 0.15) < 0.005);
  }
}
