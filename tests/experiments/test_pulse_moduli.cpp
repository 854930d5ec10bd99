// The controlled measurements on periodic snapshots (experiments/wave.hpp measure_pulse, experiments/deform.hpp
// moduli) against closed forms of bonded simple-cubic lattices:
//  * the pulse speed: a periodic sc lattice opened along z is a bundle of identical columns (chains); the pushed
//    signal travels at the chain's long-wave speed c_n = d0 sqrt(k_n / m) (PD08 eq. 4.29, n -> infinity);
//  * the control: a lattice compressed below d0 relaxes by itself once opened (as a compressed snapshot does); the
//    old far-end speed is fooled by it, the paired zero-push control gives no signal at all;
//  * the moduli: an sc lattice deformed affinely has per bond sigma_kk = -(k_n / d0) e_k, so K = k_n / (3 d0),
//    G (pure shear along the cube axes, (C11 - C12) / 2) = k_n / (2 d0), M (uniaxial, C11) = k_n / d0.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include "dustcake/aggregate/builders.hpp"
#include "dustcake/contact/pair.hpp"
#include "dustcake/contact/waves.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/experiments/deform.hpp"
#include "dustcake/experiments/embedded.hpp"
#include "dustcake/experiments/wave.hpp"
#include "support/approx.hpp"
#include "support/lattices.hpp"

using namespace dustcake;
using namespace dustcake::experiments;

namespace {
constexpr double r0 = 0.6e-6;

// A periodic nx x ny x nz sc lattice at spacing d (edges n d).
aggregate::Aggregate lattice(int nx, int ny, int nz, double d) {
  return test::periodic_bonded_block(nx, ny, nz, d, r0, "silica-pd08");
}

double normal_chain_speed() {
  const Material m = find_material("silica-pd08");
  const auto p = contact::pair_properties(m, r0, contact::Geometry::sphere_sphere);
  return contact::chain_sound_speed(0, r0, p.jkr.delta0, p.jkr.k_n, contact::sphere_mass(r0, m.density));
}

PulseSetup pulse_setup(double force) {
  PulseSetup s;
  s.wave.model = nbody::ModelConfig::normal_only();
  s.wave.force = force;
  s.wave.threshold = 2e-11;
  return s;
}
}  // namespace

TEST_CASE("pulse speed: the opened sc lattice carries the pushed signal at the chain speed, independent of the duration") {
  const double d0 = aggregate::contact_distance(find_material("silica-pd08"), r0, r0);
  const auto agg = lattice(3, 3, 16, d0);
  // 1e-9 N per column: a compression F/k_n ~ 0.007 delta0, so the contacts stay at delta0 where c_n is defined
  // (1e-8 N per column: 0.07 delta0, 1.6 % faster; 1e-7 N: ~ 0.7 delta0, stiffer contacts, 11 % faster).
  auto s = pulse_setup(9 * 1e-9);
  s.wave.threshold = 2e-12;
  const auto r = measure_pulse(agg, s);
  REQUIRE(r.measured);
  CHECK(r.bins.size() == 15);  // 15 watched grains per column at d0 < 2 r0 apart: one layer per bin of 2 r0
  CHECK(r.bins_arrived == 14);  // the far-face bin is not fitted
  const double cn = normal_chain_speed();
  // The time of flight of a pulse in a discrete chain: the long-wave speed c_n is the largest group velocity; the
  // front broadens (~ t^(1/3)) as it goes, which moves a threshold crossing by a fraction of a per cent over 15
  // grains (measured: -0.13 %); the far-face bin (reflection: early) is left out of the fit.
  MESSAGE("pulse speed " << r.speed << " +- " << r.speed_sigma << " m/s, chain speed " << cn << " m/s");
  CHECK(r.speed <= cn + 2 * r.speed_sigma);
  CHECK(r.speed >= 0.99 * cn);
  CHECK(r.speed_sigma < 0.01 * r.speed);
  // The run stops once every bin's median arrived; a longer run gives the same arrivals and speed, bit for bit.
  PulseSetup longer = s;
  longer.wave.duration = 3.0 * r.wave.simulated_time;
  const auto r2 = measure_pulse(agg, longer);
  CHECK(r2.wave.simulated_time > 2.5 * r.wave.simulated_time);
  CHECK(r2.speed == r.speed);
  CHECK(r2.intercept == r.intercept);
}

TEST_CASE("pulse speed: a relaxing (compressed, opened) lattice fools the old far-end speed, not the paired control") {
  const Material m = find_material("silica-pd08");
  const auto pair = contact::pair_properties(m, r0, contact::Geometry::sphere_sphere);
  const double d0 = aggregate::contact_distance(m, r0, r0);
  // Compressed by 0.5 delta0 per bond: once opened along z the slab expands by itself from its free faces.
  const auto agg = lattice(3, 3, 16, d0 - 0.5 * pair.jkr.delta0);
  // The old measurement with a push that moves nothing (1e-15 N): most grains "arrive", at a far-end speed well
  // above the chain speed -- the stored compression relaxing, not the push.
  WaveSetup old;
  old.model = nbody::ModelConfig::normal_only();
  old.threshold = 2e-11;
  const auto w = measure_sound_speed(agg, 1e-15, old);
  const double cn = normal_chain_speed();
  MESSAGE("old far-end speed with a 1e-15 N push: " << w.far_mean_speed << " m/s, " << w.responded << " of "
                                                   << w.grains.size() << " grains");
  CHECK(w.responded > static_cast<int>(w.grains.size()) / 2);
  CHECK(w.far_mean_speed > 1.5 * cn);
  // The control: no push, the pushed signal is exactly zero (two bitwise-equal copies): no grain arrives.
  PulseSetup s0 = pulse_setup(0.0);
  s0.wave.duration = w.simulated_time;
  const auto c0 = measure_pulse(agg, s0);
  CHECK(c0.wave.responded == 0);
  CHECK_FALSE(c0.measured);
  CHECK(c0.speed == 0.0);
  CHECK(c0.note.find("reached the median of only 0") != std::string::npos);
  // Pushed, the same relaxing slab gives a speed within the chain bound (the compressed bonds are stiffer:
  // k_n at 1.5 delta0, so the bound is that chain's speed).
  const auto r = measure_pulse(agg, pulse_setup(9 * 1e-8));
  REQUIRE(r.measured);
  const double k_c = (pair.jkr.force(1.5 * pair.jkr.delta0 * (1 + 1e-6)) - pair.jkr.force(1.5 * pair.jkr.delta0 * (1 - 1e-6))) /
                     (-3e-6 * pair.jkr.delta0);
  const double c_comp = contact::chain_sound_speed(0, r0, 1.5 * pair.jkr.delta0, std::abs(k_c), contact::sphere_mass(r0, m.density));
  MESSAGE("pulse speed of the relaxing slab " << r.speed << " m/s; chain speed at the compressed overlap " << c_comp);
  CHECK(r.speed <= 1.05 * c_comp);
  CHECK(r.speed >= 0.7 * cn);
}

TEST_CASE("pulse speed: errors") {
  const double d0 = aggregate::contact_distance(find_material("silica-pd08"), r0, r0);
  auto agg = lattice(3, 3, 4, d0);
  agg.periodic = {true, true, false};
  CHECK_THROWS_WITH_AS(measure_pulse(agg, pulse_setup(1e-7)), doctest::Contains("periodic along the slab axis"), InputError);
  auto s = pulse_setup(1e-7);
  s.wave.force = -1;
  CHECK_THROWS_WITH_AS(measure_pulse(lattice(3, 3, 4, d0), s), doctest::Contains("--force"), InputError);
  // Without the paired control a zero force is still refused (the old experiment needs a push).
  WaveSetup w;
  w.force = 0;
  CHECK_THROWS_WITH_AS(simulate_wave(open_slab(lattice(3, 3, 4, d0), 2), w), doctest::Contains("--force"), InputError);
}

TEST_CASE("moduli: +/- strain probes of the sc lattice give K = k_n/(3 d0), G = k_n/(2 d0), M = k_n/d0") {
  const Material m = find_material("silica-pd08");
  const auto pair = contact::pair_properties(m, r0, contact::Geometry::sphere_sphere);
  const double d0 = aggregate::contact_distance(m, r0, r0);
  const auto agg = lattice(4, 4, 4, d0);
  ModulusSetup s;
  s.model = nbody::ModelConfig{};  // JKR + Wada springs, no damping: an affine sc deformation turns no bond
  s.amplitude = 2e-5;              // a bond stretch of 2e-5 d0 = 0.1 delta0
  s.strain_rate = 2e4;             // 1 ns of probe: ~ 1e3 steps
  s.uniaxial = true;
  EmbeddedEngine engine;
  const auto r = moduli(engine, agg, s, "");
  // The stiffness varies over the overlaps delta0 +- d0 e: the antisymmetric response's slope lies within that
  // range of k_n (to first order it is k_n at delta0 exactly; the range is the tolerance).
  const double de = d0 * s.amplitude;
  auto k_at = [&](double delta) {
    const double h = 1e-4 * pair.jkr.delta0;
    return -(pair.jkr.force(delta + h) - pair.jkr.force(delta - h)) / (2 * h);
  };
  const double k_lo = std::min(k_at(pair.jkr.delta0 - de), k_at(pair.jkr.delta0 + de));
  const double k_hi = std::max(k_at(pair.jkr.delta0 - de), k_at(pair.jkr.delta0 + de));
  const double tol = (k_hi - k_lo) / pair.jkr.k_n + 1e-3;
  MESSAGE("K " << r.bulk.modulus << ", G " << r.shear.modulus << ", M " << r.uniaxial.modulus << " Pa; k_n/d0 = "
               << pair.jkr.k_n / d0 << " Pa; tolerance " << tol);
  CHECK_REL(r.bulk.modulus, pair.jkr.k_n / (3 * d0), tol);
  CHECK_REL(r.shear.modulus, pair.jkr.k_n / (2 * d0), tol);
  CHECK_REL(r.uniaxial.modulus, pair.jkr.k_n / d0, tol);
  // The lattice does nothing on its own: the symmetric part (the sample without the stimulus) is second order.
  CHECK(std::abs(r.bulk.drift) < 0.05 * std::abs(r.bulk.response));
  CHECK(std::abs(r.shear.drift) < 0.05 * std::abs(r.shear.response));
  // Linear response: amplitude and rate both halved give the same modulus.
  CHECK(r.converged);
  CHECK(r.bulk_change < 0.01);
  CHECK(r.shear_change < 0.01);
  CHECK(r.duration == doctest::Approx(1e-9).scale(0).epsilon(1e-12));
  // Errors: an amplitude of 0 or above 5 %, a rate of 0.
  ModulusSetup bad = s;
  bad.amplitude = 0.2;
  CHECK_THROWS_WITH_AS(moduli(engine, agg, bad, ""), doctest::Contains("--amplitude"), InputError);
  bad = s;
  bad.strain_rate = 0;
  CHECK_THROWS_WITH_AS(moduli(engine, agg, bad, ""), doctest::Contains("--strain-rate"), InputError);
}

TEST_CASE("pulse against moduli: on the sc lattice c^2 rho = K + 4G/3 (the M check of docs/validation.md)") {
  // The table's diagnostic c_s^2 rho / (K + 4G/3) must be 1 where the pulse is the long wave of the moduli: on the
  // sc lattice c_n^2 rho = (d0^2 k_n / m) (m / d0^3) = k_n / d0 = C11 = K + 4G/3 (K = k_n/(3 d0), G = k_n/(2 d0)).
  // Both measurements on the same lattice (the pulse's, 3 x 3 x 16 at d0).
  const Material m = find_material("silica-pd08");
  const auto pair = contact::pair_properties(m, r0, contact::Geometry::sphere_sphere);
  const double d0 = aggregate::contact_distance(m, r0, r0);
  const auto agg = lattice(3, 3, 16, d0);
  auto ps = pulse_setup(9 * 1e-9);
  ps.wave.threshold = 2e-12;
  const auto pulse = measure_pulse(agg, ps);
  REQUIRE(pulse.measured);
  ModulusSetup s;
  s.model = nbody::ModelConfig{};
  s.amplitude = 2e-5;
  s.strain_rate = 2e4;
  EmbeddedEngine engine;
  const auto mo = moduli(engine, agg, s, "");
  const double volume = (agg.box_hi - agg.box_lo).prod();
  const double rho = static_cast<double>(agg.size()) * contact::sphere_mass(r0, m.density) / volume;
  const double M = mo.bulk.modulus + 4.0 / 3.0 * mo.shear.modulus;
  const double ratio = pulse.speed * pulse.speed * rho / M;
  // Tolerances: the pulse lies within 1 % below c_n (the first pulse test: the front's broadening), the moduli
  // within the JKR stiffness range over the amplitude (the moduli test: ~ 1e-3).
  MESSAGE("c " << pulse.speed << " m/s, rho " << rho << " kg/m3, K " << mo.bulk.modulus << ", G " << mo.shear.modulus
               << " Pa: c^2 rho / (K + 4G/3) = " << ratio << "; k_n/d0 / M = " << pair.jkr.k_n / d0 / M);
  CHECK_REL(M, pair.jkr.k_n / d0, 3e-3);
  CHECK(ratio > 0.98 * (1 - 3e-3));
  CHECK(ratio < (1 + 2 * pulse.speed_sigma / pulse.speed) * (1 + 2 * pulse.speed_sigma / pulse.speed) * (1 + 3e-3));
}
