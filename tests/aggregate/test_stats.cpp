// Aggregate statistics: exact partial volumes against Monte Carlo and closed-form limits, inner cylinder,
// profiles, gyration radius and the power-law fit.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "dustcake/aggregate/builders.hpp"
#include "dustcake/aggregate/overlap.hpp"
#include "dustcake/aggregate/rng.hpp"
#include "dustcake/aggregate/stats.hpp"
#include "support/approx.hpp"

using namespace dustcake;
using namespace dustcake::aggregate;

namespace {
constexpr double pi = std::numbers::pi;
/// Monte Carlo volume of a unit-radius sphere at (d, 0, zc) inside the cylinder x^2 + y^2 < R^2, z_lo < z < z_hi.
std::pair<double, double> mc_volume(double d, double zc, double R, double zlo, double zhi, std::size_t n) {
  Rng rng(12345);
  std::size_t hit = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double x = rng.uniform(-1, 1), y = rng.uniform(-1, 1), z = rng.uniform(-1, 1);
    if (x * x + y * y + z * z > 1) continue;
    const double X = d + x, Z = zc + z;
    if (X * X + y * y < R * R && Z > zlo && Z < zhi) ++hit;
  }
  const double p = static_cast<double>(hit) / static_cast<double>(n);
  return {8.0 * p, 8.0 * std::sqrt(p * (1 - p) / static_cast<double>(n))};  // value and 1-sigma
}
}  // namespace

TEST_CASE("overlap: closed-form limits of sphere-slab and disc-disc") {
  const double V = 4.0 / 3.0 * pi;
  CHECK_REL(sphere_slab_volume(1, 0, -2, 2), V, 1e-15);
  CHECK_REL(sphere_slab_volume(1, 0, 0, 5), 0.5 * V, 1e-15);
  CHECK_REL(sphere_slab_volume(1, 0.5, 0, 5), pi * 1.5 * 1.5 * (3 - 1.5) / 3, 1e-14);  // cap of height 1.5
  CHECK(sphere_slab_volume(1, 0, 2, 3) == 0.0);
  // Two slabs add up.
  CHECK_REL(sphere_slab_volume(1, 0.2, -1, 0.3) + sphere_slab_volume(1, 0.2, 0.3, 2), V, 1e-14);
  CHECK_REL(disc_disc_area(1, 2, 0.5), pi, 1e-15);
  CHECK(disc_disc_area(1, 1, 2) == 0.0);
  // Equal discs at distance 1: 2 acos(1/2) - sqrt(3)/2 = 2 pi/3 - sqrt(3)/2.
  CHECK_REL(disc_disc_area(1, 1, 1), 2 * pi / 3 - std::sqrt(3.0) / 2, 1e-14);
}

TEST_CASE("overlap: sphere-cylinder volume against exact limits and Monte Carlo") {
  const double V = 4.0 / 3.0 * pi;
  CHECK_REL(sphere_cylinder_volume(1, 0.5, 0, 3, -5, 5), V, 1e-15);   // inside
  CHECK(sphere_cylinder_volume(1, 5, 0, 3, -5, 5) == 0.0);           // outside
  // Centred on a wall of radius 1000: half the sphere less the sagitta term ~ (pi/8)/R = 4e-4 of V/2.
  CHECK_REL(sphere_cylinder_volume(1, 1e3, 0, 1e3, -5, 5), 0.5 * V, 1e-3);
  CHECK(sphere_cylinder_volume(1, 1e3, 0, 1e3, -5, 5) < 0.5 * V);
  CHECK_REL(sphere_cylinder_volume(1, 0, 0, 0.5, -5, 5),              // thin cylinder through the centre:
            pi * 0.25 * 2 * std::sqrt(0.75) + 2 * pi * std::pow(1 - std::sqrt(0.75), 2) * (3 - (1 - std::sqrt(0.75))) / 3,
            1e-10);  // cylinder of height 2 sqrt(3/4) + two caps of height 1 - sqrt(3/4)
  struct Case {
    double d, zc, R, zlo, zhi;
  };
  for (const Case c : {Case{2.5, 0, 3, -5, 5}, Case{3.2, 0.3, 3, -5, 5}, Case{1.0, 0.0, 0.8, -5, 5},
                       Case{2.9, 0.4, 3, -0.2, 5}, Case{0.3, -0.7, 1.2, -1.0, 0.1}}) {
    CAPTURE(c.d);
    CAPTURE(c.zc);
    const double exact = sphere_cylinder_volume(1, c.d, c.zc, c.R, c.zlo, c.zhi);
    const auto [mc, sigma] = mc_volume(c.d, c.zc, c.R, c.zlo, c.zhi, 2'000'000);
    CHECK_MESSAGE(std::abs(exact - mc) < 4 * sigma, exact << " vs MC " << mc << " +- " << sigma);
  }
}

TEST_CASE("stats: inner cylinder of a periodic FCC block equals the lattice filling factor") {
  BuildOptions o;
  o.kind = Kind::fcc;
  o.grains = 4 * 12 * 12 * 12;
  o.periodic = true;
  const auto a = build(o);
  const auto full = compute_stats(a);
  // A cylinder spanning whole cells in z and several cells in radius: partial-volume counting makes the
  // result smooth; the residual is a surface term ~ (a/R) x lattice modulation, below 2 % here.
  const double ac = std::sqrt(2.0) * (1.2e-6 - 0.19295e-9);  // cubic cell of nearest-neighbour distance 2 r0 - delta0
  StatsOptions so;
  so.inner_radius = 4.0 * ac;
  so.inner_z_lo = 2 * ac;
  so.inner_z_hi = 10 * ac;
  const auto st = compute_stats(a, so);
  REQUIRE(st.inner);
  CHECK_REL(st.inner->filling_factor, full.filling_factor, 0.02);
  CHECK(st.inner->error < 0.05);
}

TEST_CASE("stats: slab profile of a periodic simple-cubic block is flat, exactly, over whole cells") {
  BuildOptions o;
  o.kind = Kind::simple_cubic;
  o.grains = 6 * 6 * 6;
  o.periodic = true;
  const auto a = build(o);
  const double s = 1.2e-6 - 0.19295e-9;
  // One slab per lattice plane, centred on it: each holds exactly one plane's worth of volume minus the caps
  // that poke into the neighbours, plus the caps from them: by symmetry exactly the average.
  double area = (a.box_hi.x() - a.box_lo.x()) * (a.box_hi.y() - a.box_lo.y());
  const double phi = slab_filling_factor(a, 1.5 * s, 3.5 * s, area);
  CHECK_REL(phi, compute_stats(a).filling_factor, 1e-3);  // the periodic images in z are not included: tiny edge term
}

TEST_CASE("stats: radius of gyration, coordination and power-law fit") {
  BuildOptions o;
  o.kind = Kind::chain;
  o.grains = 101;
  const auto a = build(o);
  const auto st = compute_stats(a);
  const double s = 1.2e-6 - 0.19295e-9;
  // A straight chain of n points at spacing s: R_g^2 = s^2 (n^2 - 1)/12.
  CHECK_REL(st.radius_of_gyration, s * std::sqrt((101.0 * 101.0 - 1) / 12.0), 1e-5);
  CHECK_REL(st.coordination_mean, 2.0 * 100 / 101, 1e-14);
  CHECK(st.coordination_histogram == std::vector<std::size_t>{0, 2, 99});
  const auto f = fit_power_law({1, 2, 4, 8}, {3, 12, 48, 192});
  CHECK_REL(f.slope, 2.0, 1e-12);
  CHECK_REL(f.prefactor, 3.0, 1e-12);
}
