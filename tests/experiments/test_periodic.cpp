// Periodic boundaries of the engine: a pair across the boundary behaves like the same pair inside, the periodic
// cell list equals the minimum-image brute force, the affine box rescaling, and the virial pressure of a
// single compressed pair.
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "dustcake/aggregate/builders.hpp"
#include "dustcake/contact/pair.hpp"
#include "dustcake/core/material.hpp"
#include "dustcake/experiments/isotropic.hpp"
#include "dustcake/nbody/periodic.hpp"
#include "dustcake/nbody/system.hpp"
#include "support/approx.hpp"

using namespace dustcake;
using namespace dustcake::nbody;

namespace {
constexpr double r0 = 0.6e-6;
const double L = 10e-6;

/// Two bonded grains along x at separation 2 r0 - 1.5 delta0, centred at x = xc (wrapped into the box).
System pair_at(double xc, double vrel) {
  const auto m = find_material("silica-pd08");
  const auto p = contact::pair_properties(m, r0, contact::Geometry::sphere_sphere);
  const double d = 2 * r0 - 1.5 * p.jkr.delta0;
  aggregate::Aggregate a;
  a.position = {Eigen::Vector3d(xc - d / 2, 5e-6, 5e-6), Eigen::Vector3d(xc + d / 2, 5e-6, 5e-6)};
  a.radius = {r0, r0};
  a.material = {0, 0};
  a.materials = {"silica-pd08"};
  a.contacts = {{0, 1}};
  a.box_lo = Eigen::Vector3d::Zero();
  a.box_hi = Eigen::Vector3d(L, L, L);
  a.periodic = {true, true, true};
  EngineOptions opt;
  opt.model = ModelConfig::normal_only();
  System s(a, opt);
  s.set_velocity(0, Eigen::Vector3d(0.5 * vrel, 0, 0));
  s.set_velocity(1, Eigen::Vector3d(-0.5 * vrel, 0, 0));
  s.refresh_forces();
  return s;
}
}  // namespace

TEST_CASE("periodic: a pair across the boundary behaves like the same pair inside") {
  System inside = pair_at(0.5 * L, 0.02);
  System across = pair_at(0.0, 0.02);  // grain 0 wraps to x = L - d/2, grain 1 sits at d/2
  CHECK(across.positions()[0].x() > 0.5 * L);
  CHECK(across.positions()[1].x() < 0.5 * L);
  for (int k = 0; k < 3000; ++k) {
    inside.step();
    across.step();
  }
  REQUIRE(across.contacts().size() == 1);
  const double d_in = inside.separation(0, 1).norm(), d_ac = across.separation(0, 1).norm();
  CHECK_REL(d_ac, d_in, 1e-9);  // same trajectory up to the round-off of different absolute positions
  CHECK_REL(across.energies().normal_elastic, inside.energies().normal_elastic, 1e-6);
  CHECK_REL(across.energies().kinetic(), inside.energies().kinetic(), 1e-6);
  CHECK(across.positions()[0].x() >= 0.0);
  CHECK(across.positions()[0].x() < L);
}

TEST_CASE("periodic: cell list with periodic wrap equals the minimum-image brute force") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 4; ++trial) {
    PeriodicBox box;
    box.lo = Eigen::Vector3d(-1e-6, 0, 2e-6);
    box.hi = box.lo + Eigen::Vector3d(12e-6, 9e-6 + 2e-6 * trial, 15e-6);
    box.periodic = {true, trial != 1, trial != 2};
    std::vector<Eigen::Vector3d> x;
    std::vector<double> r;
    for (int i = 0; i < 400; ++i) {
      x.emplace_back(box.lo.x() + u(rng) * 12e-6, box.lo.y() + u(rng) * 11e-6, box.lo.z() + u(rng) * 15e-6);
      r.push_back(r0 * (0.5 + u(rng)));
    }
    const auto a = find_pairs_periodic(x, r, 0.2 * r0, box);
    const auto b = find_pairs_brute_force_periodic(x, r, 0.2 * r0, box);
    CHECK(a == b);
    CHECK(a.size() > 50);
    // Pairs across the boundary are found (some pair is farther apart than the edge / 2 without the image).
    bool across = false;
    for (const auto& [i, j] : a) across = across || (x[j] - x[i]).norm() > 0.5 * 9e-6;
    CHECK(across);
  }
}

TEST_CASE("periodic: affine box rescaling and the virial pressure of one compressed pair") {
  System s = pair_at(0.5 * L, 0.0);
  const Eigen::Vector3d x0 = s.positions()[0];
  s.scale_periodic_box(0.9);
  const Eigen::Vector3d c(0.5 * L, 0.5 * L, 0.5 * L);
  CHECK_REL((s.positions()[0] - c).x(), 0.9 * (x0 - c).x(), 1e-12);
  CHECK_REL(s.periodic_box().volume(), std::pow(0.9 * L, 3), 1e-12);
  // Virial of a resting pair: P = d F_n / (3 V), F_n the repulsive JKR force at the overlap.
  System t = pair_at(0.5 * L, 0.0);
  const auto& c0 = t.contacts().front();
  const double d = t.separation(0, 1).norm();
  CHECK(c0.fn_el > 0.0);
  CHECK_REL(t.virial_pressure(), d * c0.fn_el / (3.0 * L * L * L), 1e-12);
}

TEST_CASE("isotropic compression: the filling factor follows the shrinking box") {
  aggregate::BuildOptions o;
  o.kind = aggregate::Kind::bpca;
  o.grains = 30;
  o.seed = 2;
  experiments::IsotropicSetup s;
  s.edge_speed = 5.0;  // fast: a few thousand steps
  s.max_time = 2e-7;
  s.sample_steps = 100;
  const auto r = experiments::run_isotropic(aggregate::build(o), s, false);
  REQUIRE(r.samples.size() >= 2);
  const auto& a = r.samples.front();
  const auto& b = r.samples.back();
  CHECK_REL(a.edge - b.edge, s.edge_speed * (b.time - a.time), 1e-6);  // L(t) = L0 - v t
  CHECK(b.filling_factor > a.filling_factor);
  CHECK_REL(b.filling_factor / a.filling_factor, std::pow(a.edge / b.edge, 3), 1e-9);  // affine: V ~ (mean edge)^3
}
