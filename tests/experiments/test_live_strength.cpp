// Tension, shear and their zero-strain control forked from the live state of a periodic compression
// (experiments::live_strength, IsotropicSetup::strength): on the compressed bonded sc lattice the tension starts
// from the compressed stress, peaks at the pull-off stress Fc / d^2 of its z bonds and falls (a strength), stops
// before rupture when the strain limit is short (a lower bound, flagged; so does its pure shear, whose compressed
// axis never lets the stress fall), the half-rate peak is the same, and the held control stays where it
// started (the lattice is in equilibrium at every box size: the control's change is round-off against the rise);
// on a random aggregate compressed fast the control is not zero (the compression's rate-dependent stress relaxes),
// the forks leave the compression bitwise unchanged, and a checkpoint keeps their figures.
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
#include "support/lattices.hpp"

using namespace dustcake;
using namespace dustcake::experiments;

namespace {
constexpr double r0 = 0.6e-6;

aggregate::Aggregate sc_lattice() { return test::periodic_sc(125, r0); }

/// The compressed sc lattice's first probe with strength forks up to `max_strain` of z.
ProbeResult lattice_probe(double max_strain) {
  const auto agg = sc_lattice();
  const auto j = contact::pair_properties(find_material("silica-pd08"), r0, contact::Geometry::sphere_sphere).jkr;
  IsotropicSetup s;
  s.edge_speed = 0.01;
  s.sample_steps = 10;
  s.max_filling_factor = 0.6;
  s.max_pressure = 1e11;
  const double a = 2 * r0 - j.delta0;
  const double phi0 = agg.size() * 4.0 / 3.0 * M_PI * r0 * r0 * r0 / std::pow(5 * a, 3);
  s.probe_phi = {phi0 * (1 + 3e-4)};  // linear strain -1e-4: overlap 1.6 delta0
  s.probe.max_strain = 1e-4;
  s.probe.modulus_strain = 1e-5;
  s.probe.sample_steps = 1;
  s.probe.smoothing_strain = 0;
  s.strength.phi = s.probe_phi;
  s.strength.strain_rate = 2e4;  // the z bonds break at a strain ~6e-4: ~500 steps
  s.strength.max_strain = max_strain;
  s.strength.smoothing_strain = 1.5e-5;
  s.strength.min_strain = 0;  // no rolling network: no reversal spike to skip  // 200 samples over 3e-3: 40 up to rupture
  s.strength.stress_fraction = 0.5;
  IsotropicRun run(agg, s);
  while (!run.done() && run.result().probes.empty()) run.advance(10);
  REQUIRE(run.result().probes.size() == 1);
  return run.result().probes.front();
}

aggregate::Aggregate small_bpca() {
  aggregate::BuildOptions o;
  o.kind = aggregate::Kind::bpca;
  o.grains = 30;
  o.seed = 2;
  return aggregate::build(o);
}
}  // namespace

TEST_CASE("live strength of the compressed sc lattice: from the compressed stress to the pull-off peak, past it, the "
          "control stays put, half the rate, the same peak") {
  const auto j = contact::pair_properties(find_material("silica-pd08"), r0, contact::Geometry::sphere_sphere).jkr;
  const ProbeResult p = lattice_probe(3e-3);
  const LiveStrengthResult& st = p.strength;
  REQUIRE(st.run);
  const double d1 = (p.snapshot.box_hi.x() - p.snapshot.box_lo.x()) / 5.0;
  const double peak_bound = j.Fc / (d1 * d1);  // the pull-off force of one z bond over its cross-section d^2
  // The fork starts from the live compressed state (not released from rest): S = -sigma_zz = -P of the lattice,
  // the compression's sample mean, within the first sample's stretch.
  const auto& first = st.tension.record.samples.front();
  CHECK(tensile_response(st.tension.plan, first) < 0);
  CHECK_REL(-tensile_response(st.tension.plan, first), p.pressure, 0.2);
  // Past the peak: the stress fell below half of it; the peak is the pull-off stress to the sampling (a sample
  // averages 200th of the strain limit, 1.5e-5 = 2.5 % of the strain to rupture, around a smooth maximum).
  CHECK(LiveStrengthResult::passed(st.tension));
  CHECK(st.tension.peak_passed);
  MESSAGE("sc lattice live tension: peak ", st.tension.peak_stress, " Pa at ", st.tension.peak_strain, " (Fc/d^2 = ",
          peak_bound, " Pa); half rate ", st.tension_half.peak_stress, " Pa; control change ", st.control.change,
          " Pa of a rise ", st.control.signal, " Pa; shear peak ", st.shear.peak_stress, " Pa");
  // The bound from above: a quasi-static pull (the bonds' vibration period ~1e-9 s against ~1e-8 s to rupture)
  // does not overshoot Fc by more than 1e-3; from below: a sample spans 5 % of the strain to rupture around a
  // smooth maximum of F (a quadratic maximum averaged over it loses < 1 %), plus the strain to rupture's share.
  CHECK(st.tension.peak_stress <= peak_bound * 1.001);
  CHECK(st.tension.peak_stress >= peak_bound * 0.97);
  CHECK(st.tension.peak_strain > 0);
  CHECK(st.tension.peak_strain < st.tension.record.samples.back().axis_strain.z());
  // Rate check: the lattice's pull-off is quasi-static at both rates.
  CHECK(st.rate_change >= 0);
  CHECK(st.rate_change < 0.1);
  CHECK(LiveStrengthResult::passed(st.tension_half));
  // The zero-strain control: the same fork with the box held. The lattice sits in equilibrium at its sites at every
  // box size, so nothing moves: its -sigma_zz changes only by round-off, against a rise of P + Fc/d^2.
  REQUIRE(!st.control.record.samples.empty());
  CHECK(st.control.record.steps == st.tension.record.steps);
  CHECK(st.control.signal > peak_bound);
  CHECK(std::abs(st.control.change) <= 1e-9 * st.control.signal);
  CHECK(st.control.ratio() < 1e-9);
  CHECK(st.control.peak < 0);  // still compressed: the held sample never pulls
  for (const auto& x : st.control.record.samples) CHECK(x.axis_strain.cwiseAbs().maxCoeff() == 0.0);
  // Pure shear of the lattice has no peak: the z bonds break, but the x bonds are compressed and (sigma_xx -
  // sigma_zz)/2 rises with them (1.7 MPa at 3e-3): the run ends at its strain limit, a lower bound, flagged.
  CHECK_FALSE(LiveStrengthResult::passed(st.shear));
  CHECK(st.shear.record.stop_reason == "strain reached --max-strain");
  CHECK(st.shear.peak_stress > 10.0 * peak_bound);
}

TEST_CASE("live strength: a run that stops before the peak is a lower bound, flagged") {
  const ProbeResult p = lattice_probe(2e-4);  // the z bonds break at ~6e-4
  const auto& t = p.strength.tension;
  CHECK_FALSE(LiveStrengthResult::passed(t));
  CHECK_FALSE(t.peak_passed);
  CHECK(t.record.stop_reason == "strain reached --max-strain");
  CHECK(t.peak_stress > 0);
}

TEST_CASE("live strength on a random aggregate: the control sees the relaxation, the compression is unchanged, a "
          "checkpoint keeps the figures") {
  const auto agg = small_bpca();
  IsotropicSetup s;
  s.edge_speed = 5.0;  // fast: a few thousand steps
  s.max_time = 2e-7;
  s.sample_steps = 100;
  const auto plain = run_isotropic(agg, s, false);
  REQUIRE(plain.samples.size() >= 8);
  s.probe_phi = {plain.samples[plain.samples.size() / 2].filling_factor};
  s.strength.phi = s.probe_phi;
  s.strength.max_strain = 0.05;
  const auto forked = run_isotropic(agg, s, false);
  CHECK(forked.steps == plain.steps);
  REQUIRE(forked.samples.size() == plain.samples.size());
  for (std::size_t k = 0; k < plain.samples.size(); ++k) CHECK(forked.samples[k].pressure == plain.samples[k].pressure);
  REQUIRE(forked.probes.size() == 1);
  const auto& st = forked.probes.front().strength;
  REQUIRE(st.run);
  // Default rate: 10x the compression's current strain rate.
  const auto& snap = forked.probes.front().snapshot;
  CHECK_REL(st.strain_rate, 10.0 * s.edge_speed / (snap.box_hi - snap.box_lo).mean(), 1e-12);
  // A state compressed at 5 m/s carries a rate-dependent stress that relaxes once the box is held: the control moves.
  REQUIRE(st.control.record.samples.size() >= 2);
  CHECK(tensile_response(st.tension.plan, st.control.record.samples.front()) !=
        tensile_response(st.tension.plan, st.control.record.samples.back()));
  // The control runs as long as the longer of tension and shear (it is the shear's control too).
  CHECK(st.control.record.steps == std::max(st.tension.record.steps, st.shear.record.steps));
  // Checkpointed after the forks, resumed: the same figures.
  const std::string path = "test_live_strength_ckpt.h5";
  IsotropicRun first(agg, s);
  RunControl rc;
  rc.progress = false;
  rc.checkpoint_path = path;
  rc.stop_after_steps = (plain.samples.size() / 2 + 2) * s.sample_steps;
  run(first, rc);
  REQUIRE(first.result().probes.size() == 1);
  IsotropicRun resumed(read_checkpoint(path));
  std::remove(path.c_str());
  const auto& b = resumed.result().probes.front().strength;
  CHECK(b.run);
  CHECK(b.tension.peak_stress == st.tension.peak_stress);
  CHECK(b.shear.peak_strain == st.shear.peak_strain);
  CHECK(b.tension_half.peak_stress == st.tension_half.peak_stress);
  CHECK(LiveStrengthResult::passed(b.tension) == LiveStrengthResult::passed(st.tension));
  CHECK(b.control.change == st.control.change);
  CHECK(b.rate_change == st.rate_change);
  CHECK(resumed.setup().strength.phi == s.strength.phi);
  resumed.advance();
  CHECK(resumed.result().samples.back().pressure == plain.samples.back().pressure);
}

TEST_CASE("live strength: bad set-ups refused, naming the parameter") {
  IsotropicSetup s;
  s.probe_phi = {0.3};
  s.strength.phi = {0.25};  // not a probe phi
  CHECK_THROWS_AS(s.validate(), InputError);
  s.strength.phi = {0.3};
  s.strength.max_strain = 0;
  CHECK_THROWS_AS(s.validate(), InputError);
  s.strength.max_strain = 0.3;
  s.strength.axis = 3;
  CHECK_THROWS_AS(s.validate(), InputError);
  s.strength.axis = 2;
  CHECK_NOTHROW(s.validate());
  DeformPlan held;  // a held box is a control only with a step limit and the weights of its run
  held.max_steps = 10;
  CHECK_THROWS_AS(held.validate(), InputError);
  held.response_weights = Eigen::Vector3d(0, 0, 1);
  CHECK_NOTHROW(held.validate());
  held.max_steps = 0;
  CHECK_THROWS_AS(held.validate(), InputError);
}
