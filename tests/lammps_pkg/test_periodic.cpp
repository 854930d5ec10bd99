// pair_style dustcake in a periodic box against the embedded engine (contacts across the boundary, ghost
// images on one rank, two ranks). Grains with several contacts sum their forces in another order in the two
// codes, and LAMMPS wraps positions only at neighbour rebuilds (the engine every step), so the runs agree to
// round-off that grows with the run, not bit for bit; the bound here is for a short run.
#include <doctest/doctest.h>

#include <random>

#include "dustcake/contact/pair.hpp"
#include "lammps_pkg/pkg_run.hpp"
#include "support/approx.hpp"

using namespace dustcake;
using Eigen::Vector3d;

TEST_CASE("pair dustcake vs engine: a periodic simple-cubic block with random velocities") {
  DUSTCAKE_REQUIRE_PKG_LMP(lmp);
  constexpr double r0 = 0.6e-6;
  const auto p = contact::pair_properties(find_material("silica-pd08"), r0, contact::Geometry::sphere_sphere);
  const int n = 4;
  const double a = 2 * r0 - p.jkr.delta0;
  test::PkgSetup s;
  s.name = "periodic";
  s.model[nbody::Kind::damping] = "pd08";
  s.model[nbody::Kind::asperity] = "pd08";
  s.periodic = true;
  s.box_lo = Vector3d::Zero();
  s.box_hi = Vector3d::Constant(n * a);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> N(0.0, 1.0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        test::PkgGrain g;
        g.x = Vector3d((i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a);
        g.v = 0.3 * Vector3d(N(rng), N(rng), N(rng));  // m/s: some contacts break, some grains roll
        g.w = 2e5 * Vector3d(N(rng), N(rng), N(rng));
        s.grains.push_back(g);
      }
  s.skin = 0.12 * r0;
  s.dt = test::make_engine(s).dt();
  s.steps = 400;
  s.every = 10;
  const auto E = test::run_engine_trace(s);
  for (const auto& [ranks, newton] : {std::pair{1, true}, std::pair{1, false}, std::pair{2, true}}) {
    CAPTURE(ranks);
    CAPTURE(newton);
    s.ranks = ranks;
    s.newton = newton;
    s.name = "periodic-" + std::to_string(ranks) + (newton ? "" : "-noff");
    const auto L = test::run_pkg_lmp(s, lmp);
    const auto d = test::compare(L, E, p.jkr.delta0, false, nullptr, s.box_hi - s.box_lo);
    MESSAGE(ranks << " rank(s), newton " << std::string(newton ? "on" : "off") << ": max |LAMMPS - engine| over " << s.steps << " steps: x " << d.x << " delta0, v " << d.v
                  << ", omega " << d.w << ", F " << d.F << ", T " << d.T << "; contact-count mismatches "
                  << d.contact_count_mismatch << "; ruptures " << L.tallies.back()[13] << " (engine "
                  << E.tallies.back()[13] << "), onsets " << L.tallies.back()[12]);
    CHECK(d.worst() <= 1e-8);
    CHECK(d.contact_count_mismatch == 0);
    CHECK(L.tallies.back()[13] == E.tallies.back()[13]);
    CHECK(L.tallies.back()[12] == E.tallies.back()[12]);
  }
}
