// Bulk and shear modulus from +/- small-amplitude probes and a zero-strain control forked from the live state of a
// periodic compression (experiments::live_moduli, IsotropicSetup::moduli): on the bonded sc lattice caught by the
// compression at its contact distance K = k_n/(3 d0) and G = k_n/(2 d0) (an affine stretch of the x and z bonds:
// sigma_xx - sigma_zz = 2 k_n e / d0), the held control does not move (the lattice sits at rest in equilibrium), the
// halved set gives the same moduli, the solid's bound is flagged; on a random aggregate compressed fast the control
// does move (the rate-dependent stress relaxes) and is subtracted, the compression stays bitwise unchanged, a
// checkpoint keeps the figures. The shear strength fork's own half-rate run and control (LiveStrengthResult) too.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>

#include "dustcake/aggregate/builders.hpp"
#include "dustcake/contact/pair.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/core/material.hpp"
#include "dustcake/experiments/deform.hpp"
#include "dustcake/experiments/isotropic.hpp"
#include "support/approx.hpp"
#include "support/caught_lattice.hpp"
#include "support/jkr.hpp"
#include "support/lattices.hpp"

using namespace dustcake;
using namespace dustcake::experiments;

namespace {
constexpr double r0 = 0.6e-6;

aggregate::Aggregate sc_lattice() { return test::periodic_sc(64, r0); }

contact::Jkr jkr() {
  return contact::pair_properties(find_material("silica-pd08"), r0, contact::Geometry::sphere_sphere).jkr;
}

/// The sc lattice caught at its first sample (support/caught_lattice.hpp), its moduli probed at that phi.
IsotropicSetup lattice_setup() {
  IsotropicSetup s = test::caught_lattice_setup(sc_lattice(), 4, r0, jkr());
  s.moduli.phi = s.probe_phi;
  s.moduli.amplitude = 2e-5;  // a bond stretch of 2e-5 d0 = 0.1 delta0
  s.moduli.strain_rate = 2e4; // 1 ns of probe: ~1e3 steps
  return s;
}

ProbeResult first_probe(const aggregate::Aggregate& agg, const IsotropicSetup& s) {
  IsotropicRun run(agg, s);
  while (!run.done() && run.result().probes.empty()) run.advance(10);
  REQUIRE(run.result().probes.size() == 1);
  return run.result().probes.front();
}

/// The range of the JKR stiffness over the overlaps delta0 +- d0 e (the tolerance of the lattice moduli).
double stiffness_tolerance(double d0, double e) { return test::jkr_stiffness_tolerance(jkr(), d0, e); }
}  // namespace

TEST_CASE("live moduli of the sc lattice: K = k_n/(3 d0), G = k_n/(2 d0), the control at rest does not move, halved, "
          "the same") {
  const auto j = jkr();
  IsotropicSetup s = lattice_setup();
  const ProbeResult p = first_probe(sc_lattice(), s);
  const LiveModulusResult& m = p.moduli;
  REQUIRE(m.run);
  const double d0 = (p.snapshot.box_hi.x() - p.snapshot.box_lo.x()) / 4.0;
  CHECK_REL(d0, 2 * r0 - j.delta0, 1e-6);  // caught after a strain of ~2e-8: the bonds at delta0 (to 3e-14 m)
  const double tol = stiffness_tolerance(d0, s.moduli.amplitude);
  const double K0 = j.k_n / (3 * d0), G0 = j.k_n / (2 * d0);
  MESSAGE("live sc lattice: K ", m.bulk.modulus, " Pa (+ ", m.bulk.plus, ", - ", m.bulk.minus, "; k_n/3d0 = ", K0,
          "), G ", m.shear.modulus, " Pa (k_n/2d0 = ", G0, "); halved ", m.bulk_half.modulus, " / ", m.shear_half.modulus,
          "; drift ", m.bulk.drift, " / ", m.shear.drift, " Pa against responses ", m.bulk.response, " / ", m.shear.response,
          " Pa; tolerance ", tol, "; steps ", m.bulk.plus_record.steps, " in ", m.bulk.plus_record.samples.size(), " samples");
  CHECK_REL(m.bulk.modulus, K0, tol);
  CHECK_REL(m.shear.modulus, G0, tol);
  // Unloading (+) and loading (-) alone: the bonds' stiffness on either side of delta0.
  CHECK_REL(m.bulk.plus, K0, 2 * tol);
  CHECK_REL(m.bulk.minus, K0, 2 * tol);
  // The lattice at rest in equilibrium: the held control does not move (round-off against the response), nor is
  // its box strained.
  CHECK(m.control.steps >= m.bulk.plus_record.steps);
  for (const auto& x : m.control.samples) CHECK(x.axis_strain.cwiseAbs().maxCoeff() == 0.0);
  CHECK(std::abs(m.bulk.drift) <= 1e-9 * std::abs(m.bulk.response));
  CHECK(std::abs(m.shear.drift) <= 1e-9 * std::abs(m.shear.response));
  CHECK(m.bulk.drift_ratio() < 1e-9);
  // The response: K times the volumetric strain 3e at the last sample (to the stiffness range).
  CHECK(m.bulk.response > 0);
  CHECK(m.shear.response > 0);
  // Linear: amplitude and rate both halved (the same 1 ns) give the same moduli.
  CHECK(m.duration == doctest::Approx(1e-9).scale(0).epsilon(1e-12));
  CHECK(m.bulk_change >= 0);
  CHECK(m.bulk_change < 0.01);
  CHECK(m.shear_change < 0.01);
  CHECK(LiveModulusResult::converged(m.bulk_change));
  CHECK_FALSE(LiveModulusResult::converged(-1.0));   // not run
  CHECK_FALSE(LiveModulusResult::converged(0.12));
  // No solid bound given: nothing flagged.
  CHECK_FALSE(m.bulk.above_solid);
  CHECK_FALSE(m.shear.above_solid);
}

TEST_CASE("live moduli, ramp and hold, on the sc lattice: the held plateau gives K = k_n/(3 d0), G = k_n/(2 d0), the "
          "box is held after the ramp, the control does not move, halved, the same") {
  const auto j = jkr();
  IsotropicSetup s = lattice_setup();
  s.moduli.hold_time = 0.5e-9;  // after the 1 ns ramp
  const ProbeResult p = first_probe(sc_lattice(), s);
  const LiveModulusResult& m = p.moduli;
  REQUIRE(m.run);
  const double d0 = (p.snapshot.box_hi.x() - p.snapshot.box_lo.x()) / 4.0;
  const double tol = stiffness_tolerance(d0, s.moduli.amplitude);
  const double K0 = j.k_n / (3 * d0), G0 = j.k_n / (2 * d0);
  const auto& rec = m.bulk.plus_record;
  MESSAGE("ramp and hold, sc lattice: K ", m.bulk.modulus, " +- ", m.bulk.sigma, " Pa (k_n/3d0 = ", K0, "), G ",
          m.shear.modulus, " Pa (k_n/2d0 = ", G0, "); hold ", m.hold_time, " s from sample ", rec.hold_from, " of ",
          rec.samples.size(), "; halved ", m.bulk_change, " / ", m.shear_change);
  // The hold: the nearest whole number (>= 4) of the ramp's samples to hold_time.
  const double sample_time = static_cast<double>(m.bulk.plan.sample_steps) * rec.dt;
  CHECK(std::abs(m.hold_time - std::max(s.moduli.hold_time, 4 * sample_time)) <= 0.5 * sample_time * 1.000001);
  CHECK(m.hold_time >= 4 * sample_time * 0.999999);
  // The ramp to the amplitude, then the box held: from hold_from on every edge is the ramp's last (exactly: the
  // step's scale factor is 1), the run hold_steps longer than its ramp.
  REQUIRE(rec.hold_from > 0);
  REQUIRE(rec.samples.size() >= rec.hold_from + 4);
  CHECK(rec.samples[rec.hold_from - 1].strain >= 0.5 * s.moduli.amplitude);
  CHECK(rec.stop_reason == "hold time reached");
  for (const auto* r : {&m.bulk.plus_record, &m.bulk.minus_record, &m.shear.plus_record, &m.shear.minus_record,
                        &m.bulk_half.plus_record, &m.shear_half.minus_record}) {
    REQUIRE(r->hold_from > 0);
    for (std::size_t k = r->hold_from; k < r->samples.size(); ++k)
      CHECK(r->samples[k].lengths == r->samples[r->hold_from - 1].lengths);
    CHECK(std::abs(r->samples.back().axis_strain.z()) >= s.moduli.amplitude * 0.5 * 0.999999);
  }
  // The plateau of an elastic lattice: the bonds' stiffness, as the ramp's slope.
  CHECK_REL(m.bulk.modulus, K0, tol);
  CHECK_REL(m.shear.modulus, G0, tol);
  CHECK_REL(m.bulk.plus, K0, 2 * tol);
  CHECK_REL(m.bulk.minus, K0, 2 * tol);
  CHECK(m.bulk.sigma < 1e-3 * m.bulk.modulus);  // the held lattice does not move: the plateau is flat
  // The zero-strain control (the box held throughout) does not move, and is as long as the longest run.
  CHECK(m.control.steps >= rec.steps);
  CHECK(m.control.hold_from == 0);
  for (const auto& x : m.control.samples) CHECK(x.axis_strain.cwiseAbs().maxCoeff() == 0.0);
  CHECK(std::abs(m.bulk.drift) <= 1e-9 * std::abs(m.bulk.response));
  CHECK(std::abs(m.shear.drift) <= 1e-9 * std::abs(m.shear.response));
  // Linear: the halved set (the same ramp and hold) gives the same moduli.
  CHECK(m.bulk_change >= 0);
  CHECK(m.bulk_change < 0.01);
  CHECK(m.shear_change < 0.01);
  // Without the hold the same lattice gives the ramp's slope, the same modulus to the stiffness range.
  IsotropicSetup s0 = lattice_setup();
  const ProbeResult p0 = first_probe(sc_lattice(), s0);
  CHECK(p0.moduli.bulk.plus_record.hold_from == 0);
  CHECK(p0.moduli.hold_time == 0.0);
  CHECK_REL(m.bulk.modulus, p0.moduli.bulk.modulus, 2 * tol);
}

TEST_CASE("live moduli: a modulus above the solid's is flagged") {
  const auto j = jkr();
  IsotropicSetup s = lattice_setup();
  s.moduli.convergence = false;
  const double d0 = 2 * r0 - j.delta0;
  s.moduli.solid_bulk = 0.5 * j.k_n / (3 * d0);   // below the lattice's K: flagged
  s.moduli.solid_shear = 2.0 * j.k_n / (2 * d0);  // above its G: not flagged
  const ProbeResult p = first_probe(sc_lattice(), s);
  CHECK(p.moduli.bulk.above_solid);
  CHECK_FALSE(p.moduli.shear.above_solid);
  CHECK(p.moduli.bulk_change == -1.0);  // the halved set not run
  CHECK(p.moduli.bulk_half.plus_record.samples.empty());
}

TEST_CASE("live moduli and the shear fork's own checks on a random aggregate: the control sees the relaxation and is "
          "subtracted, the compression is unchanged, a checkpoint keeps the figures") {
  aggregate::BuildOptions o;
  o.kind = aggregate::Kind::bpca;
  o.grains = 30;
  o.seed = 2;
  const auto agg = aggregate::build(o);
  IsotropicSetup s;
  s.edge_speed = 5.0;  // fast: a few thousand steps
  s.max_time = 2e-7;
  s.sample_steps = 100;
  const auto plain = run_isotropic(agg, s, false);
  REQUIRE(plain.samples.size() >= 8);
  s.probe_phi = {plain.samples[plain.samples.size() / 2].filling_factor};
  s.moduli.phi = s.probe_phi;
  s.moduli.amplitude = 1e-3;
  s.strength.phi = s.probe_phi;
  s.strength.max_strain = 0.05;
  const auto forked = run_isotropic(agg, s, false);
  CHECK(forked.steps == plain.steps);
  REQUIRE(forked.samples.size() == plain.samples.size());
  for (std::size_t k = 0; k < plain.samples.size(); ++k) CHECK(forked.samples[k].pressure == plain.samples[k].pressure);
  REQUIRE(forked.probes.size() == 1);
  const auto& m = forked.probes.front().moduli;
  REQUIRE(m.run);
  // Default rate: the compression's current strain rate.
  const auto& snap = forked.probes.front().snapshot;
  CHECK_REL(m.strain_rate, s.edge_speed / (snap.box_hi - snap.box_lo).mean(), 1e-12);
  CHECK_REL(m.duration, m.amplitude / m.strain_rate, 1e-12);
  // A state compressed at 5 m/s relaxes once the box is held: the control moves, and it is what is subtracted.
  CHECK(m.bulk.drift != 0.0);
  const auto& b = m.bulk;
  REQUIRE(b.plus_record.samples.size() >= 2);
  MESSAGE("bpca live moduli: K ", b.modulus, " (+ ", b.plus, ", - ", b.minus, ") Pa, G ", m.shear.modulus,
          " Pa; halved changes ", m.bulk_change, " / ", m.shear_change, "; drift ", b.drift, " Pa against the response ",
          b.response, " Pa");
  CHECK(std::isfinite(b.modulus));
  CHECK(std::isfinite(m.shear.modulus));
  // The shear strength fork has its own half-rate run and its own control (the held fork read with its weights).
  const auto& st = forked.probes.front().strength;
  REQUIRE(st.run);
  CHECK(st.shear_half.record.steps > st.shear.record.steps);
  CHECK(st.shear_rate_change >= 0);
  CHECK(st.shear_control.signal != 0.0);
  CHECK(st.shear_control.start != st.control.start);  // other weights: (sigma_xx - sigma_zz)/2, not -sigma_zz
  // The set-up of campaign revision 6 (the strength forks, no moduli) gives the same compression bit for bit and the
  // same strength figures: the moduli forks only read the live state.
  IsotropicSetup s6 = s;
  s6.moduli.phi.clear();
  const auto rev6 = run_isotropic(agg, s6, false);
  REQUIRE(rev6.samples.size() == forked.samples.size());
  for (std::size_t k = 0; k < rev6.samples.size(); ++k) {
    CHECK(rev6.samples[k].pressure == forked.samples[k].pressure);
    CHECK(rev6.samples[k].filling_factor == forked.samples[k].filling_factor);
  }
  REQUIRE(rev6.probes.size() == 1);
  CHECK_FALSE(rev6.probes.front().moduli.run);
  CHECK(rev6.probes.front().bulk_modulus == forked.probes.front().bulk_modulus);
  CHECK(rev6.probes.front().strength.tension.peak_stress == st.tension.peak_stress);
  CHECK(rev6.probes.front().strength.control.change == st.control.change);
  // Checkpointed after the forks, resumed: the same figures.
  const std::string path = "test_live_moduli_ckpt.h5";
  IsotropicRun first(agg, s);
  RunControl rc;
  rc.progress = false;
  rc.checkpoint_path = path;
  rc.stop_after_steps = (plain.samples.size() / 2 + 2) * s.sample_steps;
  run(first, rc);
  REQUIRE(first.result().probes.size() == 1);
  IsotropicRun resumed(read_checkpoint(path));
  std::remove(path.c_str());
  const auto& r = resumed.result().probes.front();
  CHECK(r.moduli.run);
  CHECK(r.moduli.bulk.modulus == m.bulk.modulus);
  CHECK(r.moduli.shear_half.modulus == m.shear_half.modulus);
  CHECK(r.moduli.bulk.drift == m.bulk.drift);
  CHECK(r.moduli.shear_change == m.shear_change);
  CHECK(r.strength.shear_half.peak_stress == st.shear_half.peak_stress);
  CHECK(r.strength.shear_control.change == st.shear_control.change);
  CHECK(r.strength.shear_rate_change == st.shear_rate_change);
  CHECK(resumed.setup().moduli.phi == s.moduli.phi);
  CHECK(resumed.setup().moduli.amplitude == s.moduli.amplitude);
  resumed.advance();
  CHECK(resumed.result().samples.back().pressure == plain.samples.back().pressure);
}

TEST_CASE("live moduli: bad set-ups refused, naming the parameter") {
  IsotropicSetup s;
  s.probe_phi = {0.3};
  s.moduli.phi = {0.25};  // not a probe phi
  CHECK_THROWS_WITH_AS(s.validate(), doctest::Contains("moduli phi"), InputError);
  s.moduli.phi = {0.3};
  s.moduli.amplitude = 0;
  CHECK_THROWS_WITH_AS(s.validate(), doctest::Contains("moduli amplitude"), InputError);
  s.moduli.amplitude = 0.1;
  CHECK_THROWS_WITH_AS(s.validate(), doctest::Contains("moduli amplitude"), InputError);
  s.moduli.amplitude = 1e-4;
  s.moduli.samples = 1;
  CHECK_THROWS_WITH_AS(s.validate(), doctest::Contains("moduli samples"), InputError);
  s.moduli.samples = 20;
  s.moduli.strain_rate = -1;
  CHECK_THROWS_WITH_AS(s.validate(), doctest::Contains("moduli strain rate"), InputError);
  s.moduli.strain_rate = 0;
  s.moduli.axis = 3;
  CHECK_THROWS_WITH_AS(s.validate(), doctest::Contains("moduli axis"), InputError);
  s.moduli.axis = 2;
  s.moduli.hold_time = -1e-6;
  CHECK_THROWS_WITH_AS(s.validate(), doctest::Contains("moduli hold time"), InputError);
  s.moduli.hold_time = 1e-6;
  CHECK_NOTHROW(s.validate());
  DeformPlan d;
  d.edge_speed = Eigen::Vector3d::Constant(1e-3);
  d.hold_steps = -1;
  CHECK_THROWS_WITH_AS(d.validate(), doctest::Contains("hold steps"), InputError);
}
