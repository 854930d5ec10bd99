// Stress relaxation and oscillatory strain of a periodic snapshot (experiments/relax.hpp) against closed forms:
//  * the bonded sc lattice at its contact distance d0 is an elastic network that an affine deformation keeps in
//    equilibrium (every grain's bonds stretched alike): a step strain held gives K(t) = k_n / (3 d0) and
//    G(t) = k_n / (2 d0) at every time, nothing relaxes, nothing is dissipated, no contact slips; an oscillatory
//    strain gives the storage modulus K and no loss;
//  * the zero-strain control: on a lattice whose grains were displaced (it rings and its damping dissipates) the
//    held control moves, a run of the same state with no strain is the control bit for bit (the signal vanishes
//    with the stimulus), and the step's response is taken relative to it.
#include <doctest/doctest.h>

#include <cmath>

#include "dustcake/aggregate/builders.hpp"
#include "dustcake/contact/pair.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/core/material.hpp"
#include "dustcake/experiments/common.hpp"
#include "dustcake/experiments/relax.hpp"
#include "dustcake/nbody/system.hpp"
#include "support/approx.hpp"
#include "support/jkr.hpp"
#include "support/lattices.hpp"

using namespace dustcake;
using namespace dustcake::experiments;

namespace {
constexpr double r0 = 0.6e-6;

contact::Jkr jkr() {
  return contact::pair_properties(find_material("silica-pd08"), r0, contact::Geometry::sphere_sphere).jkr;
}

double contact_distance() { return aggregate::contact_distance(find_material("silica-pd08"), r0, r0); }

/// The range of the JKR stiffness over the overlaps delta0 +- d0 e (the tolerance of the lattice moduli).
double stiffness_tolerance(double d0, double e) { return test::jkr_stiffness_tolerance(jkr(), d0, e); }

RelaxationSetup lattice_setup() {
  RelaxationSetup s;
  s.model = nbody::ModelConfig{};  // JKR + Wada springs, no damping: an affine sc deformation turns no bond
  s.amplitudes = {2e-5, 1e-5};     // bond stretches of 0.1 and 0.05 delta0
  s.rise_time = 0.2e-9;
  s.hold_time = 2e-9;
  s.samples_per_decade = 5;
  return s;
}
}  // namespace

TEST_CASE("relaxation grid: logarithmic, distinct steps, the ramp's end and the total included") {
  const auto g = relaxation_grid(1000, 37, 4);
  REQUIRE(g.size() > 5);
  CHECK(g.front() == 1);
  CHECK(g.back() == 1000);
  CHECK(std::find(g.begin(), g.end(), 37) != g.end());
  for (std::size_t k = 1; k < g.size(); ++k) CHECK(g[k] > g[k - 1]);
  // 4 per decade over 3 decades (1, 2, 3, 6, 10, 18, 32, 56, 100, ...) + the ramp's end: 13 + 1.
  CHECK(g.size() == 14);
  CHECK_THROWS_AS(relaxation_grid(0, 0, 4), InputError);
}

TEST_CASE("relaxation of the bonded sc lattice: K(t) = k_n/(3 d0), G(t) = k_n/(2 d0) at every time, no dissipation, "
          "no slips, the control at rest") {
  const double d0 = contact_distance();
  const auto agg = test::periodic_bonded_block(4, d0, r0, "silica-pd08");
  const auto j = jkr();
  const RelaxationSetup s = lattice_setup();
  const RelaxationResult r = relaxation(agg, s);
  const double K0 = j.k_n / (3 * d0), G0 = j.k_n / (2 * d0);
  REQUIRE(r.curves.size() == 4);  // bulk and shear at two amplitudes
  // The affine moduli of the normal springs: the lattice's own (at delta0 every bond has k_n).
  CHECK_REL(r.affine_bulk, K0, 1e-6);
  CHECK_REL(r.affine_shear, G0, 1e-6);
  for (const auto& c : r.curves) {
    const double tol = stiffness_tolerance(d0, c.amplitude);
    const double M0 = c.mode == DeformMode::isotropic ? K0 : G0;
    MESSAGE("sc lattice ", (c.mode == DeformMode::isotropic ? "K" : "G"), " at ", c.amplitude, ": instant ", c.instant,
            " Pa, final ", c.final, " Pa (closed form ", M0, "), released ", c.released, " J; tolerance ", tol);
    REQUIRE(c.time.size() > 5);
    // Every sample, during the ramp and held: the closed form (the strain is exactly affine).
    for (double m : c.modulus) CHECK_REL(m, M0, tol);
    for (double m : c.plus) CHECK_REL(m, M0, 2 * tol);
    CHECK_REL(c.instant, M0, tol);
    CHECK_REL(c.final, M0, tol);
    // Nothing relaxes: the instant and the final modulus agree far inside the tolerance, no energy released.
    CHECK(std::abs(c.final / c.instant - 1) < 1e-6);
    // No channel dissipates beyond the control (which dissipates nothing either), no contact slips or breaks.
    const auto& d = c.excess.back();
    CHECK(d.total() == 0.0);
    CHECK(c.slips_rolling.back() == 0.0);
    CHECK(c.slips_sliding.back() == 0.0);
    CHECK(c.slips_twisting.back() == 0.0);
  }
  // The control: the lattice at rest in equilibrium does not move.
  const auto& cs = r.control.samples;
  REQUIRE(cs.size() == r.curves.front().time.size() + 1);  // the first step: no strain yet
  const double response = 3 * K0 * s.amplitudes.front();
  for (const auto& x : cs) CHECK(std::abs(x.stress.mean() - cs.front().stress.mean()) <= 1e-9 * response);
  CHECK(cs.back().dissipated.total() == 0.0);
  CHECK(cs.back().contacts == 192);  // 4^3 grains, 3 bonds each
  CHECK(r.runs.size() == 8);
}

TEST_CASE("oscillatory strain of the bonded sc lattice: storage modulus K = k_n/(3 d0), no loss") {
  const double d0 = contact_distance();
  const auto agg = test::periodic_bonded_block(4, d0, r0, "silica-pd08");
  const auto j = jkr();
  RelaxationSetup s = lattice_setup();
  s.amplitudes = {2e-5};
  s.shear = false;
  s.period = 5e-9;       // 55 steps of 0.09 ns
  s.hold_time = 15e-9;   // 3 periods, the last 2 analysed
  const RelaxationResult r = relaxation(agg, s);
  REQUIRE(r.curves.size() == 1);
  const auto& c = r.curves.front();
  const double K0 = j.k_n / (3 * d0);
  MESSAGE("sc lattice oscillatory: storage ", c.storage, " Pa, loss ", c.loss, " Pa (K = ", K0, "); dt ", r.dt, " s, window ", r.runs.front().window, " s");
  // The lattice's response is in phase with the strain: the storage modulus is K (to the secant of the JKR
  // stiffness over the amplitude, as the step), the loss only the sampling's (a phase of one step in 55).
  CHECK_REL(c.storage, K0, stiffness_tolerance(d0, 2e-5));
  CHECK(std::abs(c.loss) < 2e-3 * K0);
}

TEST_CASE("relaxation: the zero-strain control moves on a ringing lattice, a run without strain is the control bit "
          "for bit") {
  const double d0 = contact_distance();
  auto agg = test::periodic_bonded_block(3, d0, r0, "silica-pd08");
  // Displace the grains by up to 0.2 delta0: the lattice rings and the default model's damping dissipates.
  const auto j = jkr();
  for (std::size_t i = 0; i < agg.size(); ++i)
    agg.position[i] += 0.2 * j.delta0 * Eigen::Vector3d(std::sin(1.0 + 3.0 * i), std::cos(2.0 + 5.0 * i), std::sin(7.0 * i));
  RelaxationSetup s;  // the default preset (damping on)
  s.amplitudes = {2e-5};
  s.rise_time = 0.2e-9;
  s.hold_time = 2e-9;
  s.samples_per_decade = 5;
  const RelaxationResult r = relaxation(agg, s);
  const auto& cs = r.control.samples;
  REQUIRE(cs.size() > 5);
  // The control moves: the ringing lattice's pressure changes and its damping dissipates.
  double lo = cs.front().stress.mean(), hi = lo;
  for (const auto& x : cs) {
    lo = std::min(lo, x.stress.mean());
    hi = std::max(hi, x.stress.mean());
  }
  const double K0 = j.k_n / (3 * d0);
  MESSAGE("ringing lattice: control stress range ", hi - lo, " Pa against a response of ", 3 * K0 * 2e-5,
          " Pa; control damping ", cs.back().dissipated.damping, " J");
  CHECK(hi - lo > 1e-3 * 3 * K0 * 2e-5);
  CHECK(cs.back().dissipated.damping > 0);
  // The stimulus off: the same state run with no strain (shear weights) is the control, bit for bit.
  std::vector<Material> mats{find_material("silica-pd08")};
  auto sys = make_system(agg, mats, s.model, s.dt_fraction);
  const long total = r.control.steps;
  const auto grid = relaxation_grid(total, std::lround(s.rise_time / r.dt), s.samples_per_decade);
  const RelaxationRun zero = relaxation_run(*sys, Eigen::Vector3d(-1, 0, 1), [](double) { return 0.0; }, grid, true);
  REQUIRE(zero.samples.size() == cs.size());
  for (std::size_t k = 0; k < cs.size(); ++k) {
    CHECK(zero.samples[k].stress == cs[k].stress);
    CHECK(zero.samples[k].dissipated.total() == cs[k].dissipated.total());
  }
  // With the control subtracted the step's modulus is that of the lattice to the stiffness range and the ringing
  // (the ringing is not odd in the strain: it cancels from the +/- pair to first order).
  for (const auto& c : r.curves) {
    const double M0 = c.mode == DeformMode::isotropic ? K0 : j.k_n / (2 * d0);
    CHECK_REL(c.final, M0, 0.1);
  }
}

TEST_CASE("relaxation: bad set-ups are refused naming the parameter") {
  const auto agg = test::periodic_bonded_block(3, contact_distance(), r0, "silica-pd08");
  RelaxationSetup s = lattice_setup();
  s.amplitudes = {0.0};
  CHECK_THROWS_AS(relaxation(agg, s), InputError);
  s = lattice_setup();
  s.amplitudes.clear();
  CHECK_THROWS_AS(relaxation(agg, s), InputError);
  s = lattice_setup();
  s.bulk = s.shear = false;
  CHECK_THROWS_AS(relaxation(agg, s), InputError);
  s = lattice_setup();
  s.period = 1e-9;
  s.hold_time = 1.5e-9;  // < 2 periods
  CHECK_THROWS_WITH_AS(relaxation(agg, s), doctest::Contains("relaxation hold time"), InputError);
  s = lattice_setup();
  s.rise_time = 0;
  CHECK_THROWS_AS(relaxation(agg, s), InputError);
  s = lattice_setup();
  s.samples_per_decade = 0;
  CHECK_THROWS_AS(relaxation(agg, s), InputError);
}
