// Expansion probes of the periodic compression (experiments/isotropic.hpp): the unloading bulk modulus and the
// tensile strength of a bonded simple-cubic periodic lattice against the contact law, probes leave the
// compression unchanged, periodic checkpoints resume bitwise, input errors; the sound speed of a periodic
// snapshot (open_slab + the wave experiment).
#include <doctest/doctest.h>
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "dustcake/aggregate/builders.hpp"
#include "dustcake/contact/pair.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/core/material.hpp"
#include "dustcake/experiments/isotropic.hpp"
#include "dustcake/experiments/wave.hpp"
#include "dustcake/nbody/system.hpp"
#include "support/approx.hpp"
#include "support/lattices.hpp"

using namespace dustcake;
using namespace dustcake::experiments;

namespace {
constexpr double r0 = 0.6e-6;

aggregate::Aggregate sc_lattice() { return test::periodic_sc(125, r0); }  // 5 x 5 x 5 cells: the box (5 a = 6 um) exceeds twice the interaction range (5.3 um)

contact::Jkr sc_jkr() {
  return contact::pair_properties(find_material("silica-pd08"), r0, contact::Geometry::sphere_sphere).jkr;
}

/// Range of the JKR stiffness dF/ddelta over overlaps [d_lo, d_hi] (central differences at 41 points) [N/m].
std::pair<double, double> stiffness_range(const contact::Jkr& j, double d_lo, double d_hi) {
  double kmin = 1e300, kmax = 0;
  const double h = 1e-3 * j.delta_c;
  for (int k = 0; k <= 40; ++k) {
    const double d = d_lo + (d_hi - d_lo) * k / 40.0;
    const double kk = (j.force(d + h) - j.force(d - h)) / (2 * h);
    kmin = std::min(kmin, kk);
    kmax = std::max(kmax, kk);
  }
  return {kmin, kmax};
}

aggregate::Aggregate small_bpca() {
  aggregate::BuildOptions o;
  o.kind = aggregate::Kind::bpca;
  o.grains = 30;
  o.seed = 2;
  return aggregate::build(o);
}

IsotropicSetup fast_setup() {
  IsotropicSetup s;
  s.edge_speed = 5.0;  // fast: a few thousand steps
  s.max_time = 2e-7;
  s.sample_steps = 100;
  return s;
}

void check_same_samples(const std::vector<IsotropicSample>& a, const std::vector<IsotropicSample>& b) {
  REQUIRE(a.size() == b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    CHECK(a[k].time == b[k].time);
    CHECK(a[k].edge == b[k].edge);
    CHECK(a[k].pressure == b[k].pressure);
    CHECK(a[k].filling_factor == b[k].filling_factor);
    CHECK(a[k].coordination == b[k].coordination);
    CHECK(a[k].strain == b[k].strain);
  }
}
}  // namespace

TEST_CASE("fit_line: exact line, and the slope error of a known residual pattern") {
  const auto f = fit_line({0, 1, 2, 3}, {1, 3, 5, 7});
  CHECK_REL(f.slope, 2.0, 1e-14);
  CHECK_REL(f.intercept, 1.0, 1e-14);
  CHECK(test::abs_small(f.slope_sigma, 1e-14));
  // Residuals +e, -e, -e, +e about y = x: slope 1, SSR = 4 e^2, sigma^2 = 4 e^2 / 2 / S_xx with S_xx = 5.
  const double e = 0.1;
  const auto g = fit_line({0, 1, 2, 3}, {e, 1 - e, 2 - e, 3 + e});
  CHECK_REL(g.slope, 1.0, 1e-12);
  CHECK_REL(g.slope_sigma, std::sqrt(4 * e * e / 2 / 5), 1e-12);
}

// Simple cubic, spacing a, periodic: per grain volume a^3 and three bonds (one per axis). Under an isotropic
// affine strain e every bond has length d = a (1 + e) and normal force F_n(delta = 2 r0 - d), so the virial gives
// P = (1/3V) sum r.F = 3 d F_n / (3 d^3) = F_n / d^2. With ln V = 3 ln(1 + e):
//   K = -dP/d ln V = -(1/3) dP/de = k(delta) a / (3 d^2) + 2 F_n / (3 d^2) -> k_n / (3 a) at delta = delta0,
// and the tension -P = -F_n / d^2 peaks at the JKR maximum attraction -F_n = Fc: T = Fc / d^2 ~ Fc / a^2.
// By symmetry every grain stays at its affine position (no net force, no velocity): no damping, no rolling.
TEST_CASE("probe of a bonded simple-cubic periodic lattice: K = k_n / (3 a), T = Fc / a^2") {
  const auto agg = sc_lattice();
  const auto j = sc_jkr();
  const double a = (agg.box_hi.x() - agg.box_lo.x()) / 5.0;
  CHECK_REL(a, 2 * r0 - j.delta0, 1e-12);
  ProbeSetup p;
  p.edge_speed = 0.01;
  p.max_strain = 1e-3;        // the bonds break at (delta0 + delta_c) / a = 2.9e-4
  p.modulus_strain = 1e-5;    // overlap change a e = 1.2e-11 m = 6 % of delta0
  p.sample_steps = 1;
  p.smoothing_strain = 0;  // raw samples: the peak is sharp on the scale of the default window (2e-3)
  IsotropicSetup s;
  const auto r = run_probe(agg, p, s);
  // The affine state is symmetric until the first bonds break (by round-off, one family first): the lattice then
  // fails along one set of planes and the rest recoil.
  REQUIRE(!r.curve.empty());
  CHECK(r.curve.back().coordination < 6.0);
  CHECK(r.coordination == 6.0);
  CHECK(test::abs_small(r.pressure, 1e-6 * j.Fc / (a * a)));  // built at equilibrium overlap: P = 0
  REQUIRE(r.modulus_samples >= 10);
  // The least-squares slope is an average of the local K over the window: bounded by the stiffness range over
  // the overlaps of the window, plus the geometric terms 2 F_n/(3 d^2) and a/d^2 ~ (1 - 2e), both O(e_m).
  const double em = p.modulus_strain;
  const auto [kmin, kmax] = stiffness_range(j, j.delta0 - a * em, j.delta0);
  const double K0 = j.k_n / (3 * a);
  const double tol = std::max(kmax / j.k_n - 1, 1 - kmin / j.k_n) + 4 * em;
  MESSAGE("sc lattice: K = ", r.bulk_modulus, " Pa (k_n/3a = ", K0, " Pa, tol ", tol, "), T = ", r.tensile_strength,
          " Pa (Fc/a^2 = ", j.Fc / (a * a), " Pa)");
  CHECK(tol < 0.2);
  CHECK_REL(r.bulk_modulus, K0, tol);
  CHECK(r.bulk_modulus_sigma < tol * K0);
  // T: the maximum of -F_n / d^2 sampled every step (strain 3e-7, overlap 4e-13 m = 0.3 % of delta_c: the sampled
  // maximum of the smooth F(delta) is within ~1e-5 of Fc); d = a (1 + e*) with e* < 3e-4.
  CHECK_REL(r.tensile_strength, j.Fc / (a * a), 1e-3);
  CHECK(r.tensile_strain > 0.0);
  CHECK(r.tensile_strain < (j.delta0 + j.delta_c) / a * 1.05);
  // Averaged over a window of 1e-4 strain (a third of the way to rupture) the peak is lower but of the same order.
  p.smoothing_strain = 1e-4;
  const auto rs = run_probe(agg, p, s);
  CHECK(rs.tensile_strength < r.tensile_strength);
  CHECK(rs.tensile_strength > 0.5 * r.tensile_strength);
}

TEST_CASE("in-run probe of the compressed sc lattice: K at the compressed overlap") {
  const auto agg = sc_lattice();
  const auto j = sc_jkr();
  IsotropicSetup s;
  s.edge_speed = 0.01;
  s.sample_steps = 10;
  s.max_filling_factor = 0.6;
  const double a = 2 * r0 - j.delta0;
  const double phi0 = agg.size() * 4.0 / 3.0 * M_PI * r0 * r0 * r0 / std::pow(5 * a, 3);
  s.probe_phi = {phi0 * (1 + 3e-4)};  // linear strain -1e-4: overlap + 1.2e-10 m = 0.6 delta0
  s.max_time = 0;
  s.max_pressure = 1e11;
  s.probe.max_strain = 3e-4;
  s.probe.modulus_strain = 1e-5;
  s.probe.sample_steps = 1;
  s.probe.smoothing_strain = 0;
  IsotropicRun run(agg, s);
  while (!run.done() && run.result().probes.empty()) run.advance(10);
  REQUIRE(run.result().probes.size() == 1);
  const auto& p = run.result().probes.front();
  const double d1 = (p.snapshot.box_hi.x() - p.snapshot.box_lo.x()) / 5.0;
  const double delta1 = 2 * r0 - d1;
  CHECK(delta1 > 1.5 * j.delta0);
  const double F1 = j.force(delta1);
  CHECK_REL(p.pressure, F1 / (d1 * d1), 0.02);  // sample mean over the last 10 steps of the compression
  const auto [kmin, kmax] = stiffness_range(j, delta1 - d1 * 1e-5, delta1);
  // K = k a / (3 d^2) + 2 F_n / (3 d^2) at the start (see the previous test); the fit averages over the window.
  const double geo = 2 * F1 / (3 * d1 * d1);
  const double lo = kmin / (3 * d1) + geo, hi = kmax / (3 * d1) + geo;
  MESSAGE("compressed sc: delta = ", delta1, " m, K = ", p.bulk_modulus, " Pa in [", lo, ", ", hi, "] (+-4e-5)");
  CHECK(p.bulk_modulus > lo * (1 - 4e-5));
  CHECK(p.bulk_modulus < hi * (1 + 4e-5));
  CHECK(p.snapshot.periodic == std::array<bool, 3>{true, true, true});
  CHECK(p.snapshot.contacts.size() == 3 * agg.size());
  CHECK(p.snapshot.contact_n1.size() == p.snapshot.contacts.size());
}

TEST_CASE("probes leave the compression bitwise unchanged, probe results of a random aggregate") {
  const auto agg = small_bpca();
  auto s = fast_setup();
  const auto plain = run_isotropic(agg, s, false);
  REQUIRE(plain.samples.size() >= 6);
  s.probe_phi = {plain.samples[2].filling_factor, plain.samples[plain.samples.size() / 2].filling_factor};
  s.snapshot_phi = {plain.samples[3].filling_factor};
  const auto probed = run_isotropic(agg, s, false);
  CHECK(probed.steps == plain.steps);
  CHECK(probed.stop_reason == plain.stop_reason);
  check_same_samples(plain.samples, probed.samples);
  REQUIRE(probed.probes.size() == 2);
  REQUIRE(probed.snapshots.size() == 1);
  for (std::size_t k = 0; k < 2; ++k) {
    const auto& p = probed.probes[k];
    CHECK(p.filling_factor == (k == 0 ? plain.samples[2].filling_factor : s.probe_phi[1]));
    CHECK(p.pressure == plain.samples[k == 0 ? 2 : plain.samples.size() / 2].pressure);
    CHECK(p.edge_speed == s.edge_speed);
    REQUIRE(!p.curve.empty());
    CHECK(p.curve.back().strain > 0.0);
    CHECK(std::isfinite(p.bulk_modulus));
    CHECK(p.modulus_samples >= 3);
    CHECK(p.tensile_strength >= 0.0);
    CHECK(p.snapshot.size() == agg.size());
    CHECK(p.snapshot.any_periodic());
  }
}

TEST_CASE("periodic compression: checkpoint + resume gives bitwise the same run (probes on both sides)") {
  const auto agg = small_bpca();
  auto s = fast_setup();
  const auto plain = run_isotropic(agg, s, false);
  REQUIRE(plain.samples.size() >= 8);
  s.probe_phi = {plain.samples[2].filling_factor, plain.samples[plain.samples.size() - 3].filling_factor};
  s.snapshot_phi = {plain.samples[1].filling_factor};
  IsotropicRun full(agg, s);
  full.advance();
  const std::string path = "test_probes_ckpt.h5";
  IsotropicRun first(agg, s);
  RunControl rc;
  rc.progress = false;
  rc.checkpoint_path = path;
  rc.stop_after_steps = (plain.samples.size() / 2) * s.sample_steps + 37;  // mid-sample
  run(first, rc);
  REQUIRE(!first.done());
  REQUIRE(first.result().probes.size() == 1);
  IsotropicRun resumed(read_checkpoint(path));
  std::remove(path.c_str());
  CHECK(resumed.result().probes.size() == 1);
  CHECK(resumed.result().snapshots.size() == 1);
  resumed.advance();
  const auto& A = full.result();
  const auto& B = resumed.result();
  CHECK(B.steps == A.steps);
  CHECK(B.stop_reason == A.stop_reason);
  check_same_samples(A.samples, B.samples);
  REQUIRE(B.probes.size() == 2);
  for (std::size_t k = 0; k < 2; ++k) {
    CHECK(B.probes[k].bulk_modulus == A.probes[k].bulk_modulus);
    CHECK(B.probes[k].tensile_strength == A.probes[k].tensile_strength);
    check_same_samples(A.probes[k].curve, B.probes[k].curve);
    REQUIRE(B.probes[k].snapshot.size() == A.probes[k].snapshot.size());
    CHECK(B.probes[k].snapshot.position == A.probes[k].snapshot.position);
    CHECK(B.probes[k].snapshot.contacts == A.probes[k].snapshot.contacts);
    CHECK(B.probes[k].snapshot.box_hi == A.probes[k].snapshot.box_hi);
  }
  CHECK(B.snapshots.front().cake.position == A.snapshots.front().cake.position);
}

TEST_CASE("checkpoints written before the periodic box read back with open boundaries") {
  const auto agg = small_bpca();
  IsotropicRun r(agg, fast_setup());
  r.advance(10);
  const std::string path = "test_probes_nobox.h5";
  write_checkpoint(path, r.checkpoint());
  {
    const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    REQUIRE(f >= 0);
    CHECK(H5Ldelete(f, "system/box", H5P_DEFAULT) >= 0);
    H5Fclose(f);
  }
  const auto c = read_checkpoint(path);
  std::remove(path.c_str());
  CHECK(!c.system.box.any());
  CHECK(c.system.x.size() == agg.size());
}

TEST_CASE("probe input errors name the parameter, value and range") {
  const auto agg = small_bpca();
  auto s = fast_setup();
  s.probe_phi = {0.9};
  CHECK_THROWS_WITH_AS(IsotropicRun(agg, s), doctest::Contains("--probe-phi"), InputError);
  s.probe_phi = {1e-6};  // below the initial filling factor
  CHECK_THROWS_WITH_AS(IsotropicRun(agg, s), doctest::Contains("above the initial filling factor"), InputError);
  s.probe_phi = {};
  s.probe.modulus_strain = 0.5;  // above max_strain
  CHECK_THROWS_WITH_AS(IsotropicRun(agg, s), doctest::Contains("--modulus-strain"), InputError);
  // The stand-alone probe wants a snapshot periodic in x, y and z.
  CHECK_THROWS_WITH_AS(run_probe(agg, ProbeSetup{}), doctest::Contains("not periodic"), InputError);
  ProbeSetup fast;
  fast.edge_speed = 90;  // the modulus window would hold fewer than 3 samples
  fast.sample_steps = 200;
  CHECK_THROWS_WITH_AS(run_probe(sc_lattice(), fast), doctest::Contains("--probe-speed"), InputError);
}

// The periodic sc lattice opened along z is 25 identical 5-grain columns; pushed with 25 F on the bottom layer,
// each column is the 5-grain chain pushed with F (the lateral bonds neither stretch nor shear: neighbouring columns
// move identically). So its far-end speed equals that of the chain, to round-off.
TEST_CASE("sound speed of a periodic snapshot: the opened sc lattice is a bundle of chains") {
  const auto agg = sc_lattice();
  const auto slab = open_slab(agg, 2);
  CHECK(slab.contacts.size() == agg.contacts.size() - 25);  // the bonds across the z boundary are cut
  CHECK(slab.periodic == std::array<bool, 3>{true, true, false});
  WaveSetup s;
  s.model = nbody::ModelConfig::normal_only();
  s.threshold = 5e-11;
  const auto r = measure_sound_speed(agg, 25 * 1e-7, s);
  CHECK(r.pushed == 25);
  CHECK(r.responded == 100);
  aggregate::BuildOptions o;
  o.kind = aggregate::Kind::chain;
  o.grains = 5;
  o.radius = r0;
  WaveSetup sc = s;
  sc.force = 1e-7;
  sc.direction = Eigen::Vector3d::UnitX();
  const auto c = simulate_wave(aggregate::build(o), sc);
  REQUIRE(c.responded == 4);
  CHECK(r.far_mean_speed > 100.0);
  CHECK_REL(r.far_mean_speed, c.far_mean_speed, 1e-6);
  CHECK_THROWS_WITH_AS(open_slab(slab, 2), doctest::Contains("open along z"), InputError);
  // The wave experiment itself refuses a direction along a periodic axis.
  WaveSetup bad = s;
  bad.direction = Eigen::Vector3d::UnitX();
  CHECK_THROWS_WITH_AS(simulate_wave(slab, bad), doctest::Contains("periodic along x"), InputError);
}
