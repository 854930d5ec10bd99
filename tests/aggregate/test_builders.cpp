// Aggregate builders: reproducibility, contact geometry against brute force, lattice filling factors and
// coordination, RBD bulk filling factor, fractal dimensions, cuts and the PD08 cake.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "aggregate/check_helpers.hpp"
#include "dustcake/aggregate/builders.hpp"
#include "dustcake/aggregate/stats.hpp"
#include "dustcake/contact/pair.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/core/geometry.hpp"
#include "support/approx.hpp"

using namespace dustcake;
using namespace dustcake::aggregate;

namespace {
constexpr double r0 = 0.6e-6;
double delta0() {
  return contact::pair_properties(find_material("silica-pd08"), r0, contact::Geometry::sphere_sphere).jkr.delta0;
}
Aggregate make(Kind k, std::size_t n, std::uint64_t seed = 7, bool periodic = false) {
  BuildOptions o;
  o.kind = k;
  o.grains = n;
  o.seed = seed;
  o.periodic = periodic;
  return build(o);
}
void check_geometry(const Aggregate& a, bool tree, bool connected = true) {
  const double d0 = delta0();
  const auto g = test::brute_force_geometry(a, d0);
  // Contacts sit at 2 r0 - delta0 to round-off: positions ~1e-5 m carry ~1e-21 m of error, so 1e-6 delta0
  // (2e-16 m) is loose for round-off and 6 orders tighter than the overlap itself.
  CHECK_MESSAGE(g.max_contact_error <= 1e-6 * d0, "max contact error " << g.max_contact_error);
  CHECK(g.free_touching == 0);
  CHECK(g.min_free_gap >= 0.0);
  CHECK(g.duplicate_contacts == 0);
  if (connected) CHECK(g.connected);
  if (tree) CHECK(a.contacts.size() == a.size() - 1);
}
}  // namespace

TEST_CASE("aggregate: delta0 of the builders is PD08 silica's 0.19295 nm (physics.md table A)") {
  CHECK_PRINTED(delta0() * 1e9, 0.19295, 5);
  const auto a = make(Kind::chain, 3);
  CHECK_REL((a.position[1] - a.position[0]).norm(), 2 * r0 - 0.19295e-9, 1e-5);
}

TEST_CASE("aggregate: same seed gives a bit-identical aggregate, another seed a different one") {
  for (Kind k : {Kind::pca, Kind::bpca, Kind::bcca, Kind::rbd, Kind::random_chain}) {
    CAPTURE(to_string(k));
    const auto a = make(k, 512, 11), b = make(k, 512, 11), c = make(k, 512, 12);
    REQUIRE(a.size() == b.size());
    bool same = true, differ = false;
    for (std::size_t i = 0; i < a.size(); ++i) {
      same = same && a.position[i] == b.position[i];
      differ = differ || a.position[i] != c.position[i];
    }
    CHECK(same);
    CHECK(a.contacts == b.contacts);
    CHECK(differ);
  }
}

TEST_CASE("aggregate: every builder bonds at delta0 and leaves no unintended overlap (brute force)") {
  SUBCASE("pca") { check_geometry(make(Kind::pca, 1500), true); }
  SUBCASE("bpca") { check_geometry(make(Kind::bpca, 1500), true); }
  SUBCASE("bcca") { check_geometry(make(Kind::bcca, 1024), true); }
  SUBCASE("random chain") { check_geometry(make(Kind::random_chain, 800), true); }
  SUBCASE("chain") { check_geometry(make(Kind::chain, 50), true); }
  SUBCASE("rbd open") {
    const auto a = make(Kind::rbd, 1500);
    check_geometry(a, false);
    CHECK(a.contacts.size() + a.substrate_contacts.size() == a.size());
  }
  SUBCASE("rbd periodic") {
    const auto a = make(Kind::rbd, 1500, 7, true);
    check_geometry(a, false);
    CHECK(a.contacts.size() + a.substrate_contacts.size() == a.size());
    // Substrate grains rest at r0 - delta0(sphere-flat) above z = 0.
    const double d0f = contact::pair_properties(find_material("silica-pd08"), r0, contact::Geometry::sphere_flat).jkr.delta0;
    for (int i : a.substrate_contacts) CHECK(test::abs_small(a.position[i].z() - (r0 - d0f), 1e-6 * d0f));
  }
  SUBCASE("lattices") {
    check_geometry(make(Kind::simple_cubic, 216), false);
    check_geometry(make(Kind::fcc, 256), false);
    check_geometry(make(Kind::fcc, 4 * 27, 1, true), false);
  }
}

TEST_CASE("aggregate: lattice filling factors pi/6 and pi/(3 sqrt 2) at spacing 2 r0 - delta0, coordination 6 and 12") {
  // Full spheres of radius r0 on a lattice of nearest-neighbour distance s = 2 r0 - delta0: phi = phi_touch
  // (2 r0 / s)^3 (the overlap lenses are counted twice, as in N v / V).
  const double f = std::pow(2 * r0 / (2 * r0 - delta0()), 3);
  const auto sc = compute_stats(make(Kind::simple_cubic, 125, 1, true));
  CHECK(sc.filling_factor_method == "periodic-box");
  CHECK_REL(sc.filling_factor, std::numbers::pi / 6 * f, 1e-12);
  CHECK(sc.coordination_mean == 6.0);
  CHECK(sc.coordination_histogram.size() == 7);
  CHECK(sc.coordination_histogram[6] == 125);
  const auto fcc = compute_stats(make(Kind::fcc, 4 * 64, 1, true));
  CHECK_REL(fcc.filling_factor, std::numbers::pi / (3 * std::numbers::sqrt2) * f, 1e-12);
  CHECK_REL(fcc.filling_factor, 0.74048, 1e-3);  // overlap correction is 3 delta0 / 2 r0 ~ 5e-4
  CHECK(fcc.coordination_mean == 12.0);
  CHECK(fcc.coordination_histogram[12] == 256);
  // Open lattice: interior grains keep 12, surface ones fewer.
  const auto open = compute_stats(make(Kind::fcc, 4 * 64));
  CHECK(open.coordination_mean < 12.0);
  CHECK(open.coordination_histogram.back() > 0);
  CHECK(open.coordination_histogram.size() == 13);
}

TEST_CASE("aggregate: RBD bulk filling factor is 0.15 (Blum & Schraepler 2004)") {
  // Monodisperse ballistic deposition with hit and stick. Across seeds the bulk-slab value of a 30 r0 wide
  // periodic deposit of 2e4 grains scatters by sigma ~ 0.004 (8 seeds: mean 0.1507); the mean of 3 seeds
  // has sigma ~ 0.0023, so +-0.008 is ~3.5 sigma around the measured 0.15 +- 0.01 of the lab cakes.
  double sum = 0;
  for (std::uint64_t s : {1, 2, 3}) {
    const auto st = compute_stats(make(Kind::rbd, 20000, s, true));
    REQUIRE(st.filling_factor_method == "rbd-bulk-slab");
    sum += st.filling_factor;
  }
  CHECK(std::abs(sum / 3 - 0.15) < 0.008);
}

TEST_CASE("aggregate: fractal dimensions of BCCA, BPCA, PCA and chains") {
  SUBCASE("BCCA ~ 1.9") {
    // Hierarchical R_g(N) fit over all sub-clusters from N = 16 (rg-hierarchical). Measured: 1.86 +- 0.05
    // (seed to seed, N = 16384); the literature's 1.9-2.0 refers to large N, small levels sit near 1.8-1.85.
    double sum = 0;
    for (std::uint64_t s : {1, 2, 3, 4}) {
      const auto st = compute_stats(make(Kind::bcca, 2048, s));
      REQUIRE(st.fractal_dimension_method == "rg-hierarchical");
      sum += st.fractal_dimension;
    }
    const double D = sum / 4;
    CHECK(D > 1.78);
    CHECK(D < 2.0);
  }
  SUBCASE("BPCA -> 3 with a finite-size deficit") {
    // R_g(N) prefix fit from N = 256 to 2e4: the density falls slowly from the dense seed region outwards,
    // so the effective D is 2.9-2.95 (2.95 at 1e5 grains) rather than 3.
    StatsOptions so;
    so.fit_n_min = 256;
    const auto st = compute_stats(make(Kind::bpca, 20000, 3), so);
    CHECK(st.fractal_dimension_method == "rg-prefix");
    CHECK(st.fractal_dimension > 2.85);
    CHECK(st.fractal_dimension < 3.02);
    CHECK(st.filling_factor > 0.12);  // characteristic-radius phi of BPCA: ~0.14 at 1e4-1e5 grains
    CHECK(st.filling_factor < 0.16);
  }
  SUBCASE("PCA (linear impact parameter) is compact and denser than BPCA") {
    StatsOptions so;
    so.fit_n_min = 256;
    const auto p = compute_stats(make(Kind::pca, 20000, 3), so);
    const auto b = compute_stats(make(Kind::bpca, 20000, 3), so);
    CHECK(p.fractal_dimension > 2.8);
    CHECK(p.fractal_dimension < 3.02);
    CHECK(p.filling_factor > b.filling_factor);
  }
  SUBCASE("mass-radius method: 3 for homogeneous material, BCCA's D for a BCCA read without growth order") {
    const auto fcc = compute_stats(make(Kind::fcc, 4 * 1000, 1, true));
    CHECK(fcc.fractal_dimension_method == "mass-radius");
    CHECK(std::abs(fcc.fractal_dimension - 3.0) < 0.02);  // lattice discreteness at r >= 4 r0: measured 2.9987
    auto b = make(Kind::bcca, 4096, 2);
    const double D_h = compute_stats(b).fractal_dimension;
    b.set_provenance("growth_order", "false");
    const auto st = compute_stats(b);
    CHECK(st.fractal_dimension_method == "mass-radius");
    CHECK(std::abs(st.fractal_dimension - D_h) < 0.15);  // two estimators of one aggregate's D
  }
  SUBCASE("straight chain: D = 1 exactly") {
    const auto st = compute_stats(make(Kind::chain, 512));
    CHECK_REL(st.fractal_dimension, 1.0, 2e-2);  // R_g = L/sqrt(12) only asymptotically (+1/N^2 terms)
  }
}

TEST_CASE("aggregate: the PD08 cake, 291 grains of 0.6 um in d = h = 13.2 um, has phi = 0.1458") {
  const double V = geometry::cylinder_volume(13.2e-6, 13.2e-6);
  CHECK_PRINTED(geometry::filling_factor(291, r0, V), 0.1458, 3);
  CutShape s;
  s.kind = "cylinder";
  s.diameter = s.height = 13.2e-6;
  CHECK_REL(s.volume(), V, 1e-15);
}

TEST_CASE("aggregate: RBD cut recipe reproduces the PD08 cake") {
  BuildOptions o;
  o.kind = Kind::rbd;
  o.periodic = true;
  CutShape s;
  s.kind = "cylinder";
  s.diameter = s.height = 13.2e-6;
  s.centre = Eigen::Vector3d(std::nan(""), std::nan(""), std::nan(""));
  o.cut = s;
  const double v = 4.0 / 3.0 * std::numbers::pi * r0 * r0 * r0;
  SUBCASE("plain cut: phi = 0.15 +- counting noise") {
    // One cut holds ~290 grains; seed-to-seed sigma ~ 0.005 (measured over 4 seeds: 0.146-0.155).
    for (std::uint64_t seed : {2, 3}) {
      o.seed = seed;
      const auto a = build(o);
      const auto st = compute_stats(a);
      CHECK(st.filling_factor_method == "cut-shape");
      CHECK(std::abs(st.filling_factor - 0.15) < 0.015);
      check_geometry(a, false, false);
      for (const auto& p : a.position) CHECK(s.diameter * 0.5 >= std::hypot(p.x() - a.cut.centre.x(), p.y() - a.cut.centre.y()));
    }
  }
  SUBCASE("--filling-factor selects a cut within one grain of the target") {
    o.seed = 1;
    o.target_filling_factor = 0.1458;
    const auto a = build(o);
    const auto st = compute_stats(a);
    CHECK(std::abs(st.filling_factor - 0.1458) <= v / s.volume());
    CHECK((a.size() >= 290 && a.size() <= 292));
  }
}

TEST_CASE("aggregate: cuts keep the grains inside and their contacts") {
  const auto a = make(Kind::bpca, 3000, 5);
  CutShape s;
  s.kind = "box";
  s.size = Eigen::Vector3d(10e-6, 8e-6, 6e-6);
  s.centre = Eigen::Vector3d(0.5e-6, 0, -0.5e-6);
  const auto c = cut(a, s);
  std::size_t inside = 0;
  for (const auto& p : a.position) inside += s.contains(p) ? 1 : 0;
  CHECK(c.size() == inside);
  for (const auto& p : c.position) CHECK(s.contains(p));
  check_geometry(c, false, false);  // a cut may disconnect; check bonds and overlaps only
  CHECK(c.provenance_value("growth_order") == "false");
}

TEST_CASE("aggregate: invalid options are InputErrors naming the parameter") {
  BuildOptions o;
  o.kind = Kind::bcca;
  o.grains = 1000;
  CHECK_THROWS_AS(build(o), InputError);
  o.kind = Kind::bpca;
  o.grains = 0;
  CHECK_THROWS_AS(build(o), InputError);
  o.grains = 10;
  o.radius = -1;
  CHECK_THROWS_AS(build(o), InputError);
  o.radius = r0;
  o.material = "no-such-material";
  CHECK_THROWS_AS(build(o), InputError);
  CHECK_THROWS_AS(parse_kind("dla"), InputError);
  o.material = "silica-pd08";
  o.kind = Kind::rbd;
  o.substrate_width = 2e-6;
  CHECK_THROWS_AS(build(o), InputError);
}
