// `table build` library pieces: presets and errors, the strain-rate scaling, run files (bit-exact round trip,
// key check), phi binning, and the assembly of a table from synthetic compression curves of known Sigma(phi).
// (The fits themselves are tested in test_fits.cpp; the campaign end to end in tests/cli/table_build.cmake.)
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "dustcake/core/error.hpp"
#include "dustcake/core/material.hpp"
#include "dustcake/experiments/embedded.hpp"
#include "dustcake/lammps/engine.hpp"
#include "dustcake/tables/build.hpp"
#include "dustcake/tables/fits.hpp"
#include "dustcake/tables/miluphcuda.hpp"
#include "support/approx.hpp"

using namespace dustcake;
using namespace dustcake::tables;

TEST_CASE("table build: quality presets and input errors") {
  CHECK(parse_quality("quick") == Quality::quick);
  CHECK(parse_quality("standard") == Quality::standard);
  CHECK(parse_quality("high") == Quality::high);
  CHECK_THROWS_AS(parse_quality("best"), InputError);
  CHECK(quality_preset(Quality::quick).grains < quality_preset(Quality::standard).grains);
  CHECK(quality_preset(Quality::standard).grains < quality_preset(Quality::high).grains);
  // The engines the build takes (the CLI's --engine/--ranks checks are tests/cli/table_build.cmake's).
  lammps::EngineOptions eo;
  eo.run.ranks = 0;
  CHECK_THROWS_AS(lammps::LammpsEngine{eo}, InputError);  // ranks >= 1
  eo.run.ranks = 2;
  CHECK(lammps::LammpsEngine(eo).name() == "lammps");
  CHECK(experiments::EmbeddedEngine().name() == "embedded");
  BuildConfig c;
  c.work_dir = "unused";
  c.grains = 10;
  CHECK_THROWS_AS(assemble_from_runs(c, {}), InputError);
  c.grains = 0;
  c.material = "unobtainium";
  CHECK_THROWS_AS(assemble_from_runs(c, {}), InputError);
  c.material = "silica-pd08";
  c.radius = 1.0;
  CHECK_THROWS_AS(assemble_from_runs(c, {}), InputError);
}

TEST_CASE("table build: strain rate scaled with c_roll / r0, cake width") {
  const Material si = find_material("silica-pd08");
  // validation.md: the analytic rolling speed of silica-pd08 at 0.6 um, eq. 4.33 with 6 pi gamma, n -> inf, is 16.8 m/s.
  CHECK_REL(rolling_sound_speed(si, 0.6e-6), 16.8, 0.005);
  // The quasi-static rate of the rate study (docs/validation.md "Size, seeds and rate").
  CHECK_REL(campaign_strain_rate(si, 0.6e-6), 3.5e3, 1e-12);
  // c_roll = (2 r0 - delta0) sqrt(k/m) with k = 6 pi gamma independent of r0 and m ~ r0^3: c_roll / r0 ~ r0^-3/2
  // (up to delta0 / r0, ~1e-3), so doubling r0 divides the rate by 2^1.5.
  CHECK_REL(campaign_strain_rate(si, 1.2e-6), 3.5e3 / std::pow(2.0, 1.5), 2e-3);
  // W^3 * 0.15 = N (4/3) pi r0^3
  const double w = campaign_cake_width(300, 0.6e-6);
  CHECK_REL(w * w * w * 0.15, 300 * 4.0 / 3.0 * std::numbers::pi * std::pow(0.6e-6, 3), 1e-12);
}

namespace {

RunRecord synthetic_run(std::uint64_t seed, const sirono::StrengthParams& sp, double noise) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, noise);
  RunRecord r;
  r.seed = seed;
  r.grains = 100;
  r.steps = 1000;
  r.dt = 1e-10;
  r.edge_speed = 0.1;
  r.initial_edge = 1e-5;
  r.stop_reason = "filling factor reached --max-filling-factor";
  for (int i = 0; i <= 400; ++i) {
    experiments::IsotropicSample x;
    x.filling_factor = 0.08 + 0.37 * i / 400.0;
    x.time = 1e-8 * i;
    x.edge = 1e-5 * std::cbrt(0.08 / x.filling_factor);
    x.volume = x.edge * x.edge * x.edge;
    // Box not closed below phi 0.12: pressure noise about zero; above, Sigma(phi) with log-normal scatter.
    x.pressure = x.filling_factor < 0.12 ? 0.5 * n(rng) : sirono::branch(sp, x.filling_factor) * std::exp(n(rng));
    x.coordination = 2.0 + 5.0 * x.filling_factor;
    r.samples.push_back(x);
  }
  // Probes with known power laws and 3 % scatter: T = 300 Pa (phi/0.3)^3, K = 1e5 Pa (phi/0.3)^4, c = 30 m/s (phi/0.3).
  for (double phi : {0.2, 0.25, 0.3, 0.35, 0.4}) {
    ProbeRecord q;
    q.phi = phi;
    q.pressure = sirono::branch(sp, phi);
    q.tensile_strength = 300.0 * std::pow(phi / 0.3, 3.0) * std::exp(0.03 * n(rng));
    q.tensile_strain = 0.005;
    q.bulk_modulus = 1e5 * std::pow(phi / 0.3, 4.0) * std::exp(0.03 * n(rng));
    q.bulk_modulus_sigma = 0.01 * q.bulk_modulus;
    q.coordination = 3.0;
    q.sound_speed = 30.0 * (phi / 0.3) * std::exp(0.03 * n(rng));
    q.sound_responded = 50;
    r.probes.push_back(q);
  }
  return r;
}

}  // namespace

TEST_CASE("table build: run files round-trip bit-exactly and check their key") {
  const sirono::StrengthParams sp{1000.0, 0.05, 0.6, 0.8, 1.0};
  const RunRecord r = synthetic_run(3, sp, 0.05);
  const std::string text = run_to_text(r, "key-A");
  RunRecord back;
  REQUIRE(run_from_text(text, "key-A", back));
  CHECK(back.seed == r.seed);
  CHECK(back.steps == r.steps);
  CHECK(back.dt == r.dt);
  CHECK(back.stop_reason == r.stop_reason);
  REQUIRE(back.probes.size() == r.probes.size());
  CHECK(back.probes[2].tensile_strength == r.probes[2].tensile_strength);
  CHECK(back.probes[4].sound_speed == r.probes[4].sound_speed);
  CHECK(back.probes[1].sound_responded == r.probes[1].sound_responded);
  REQUIRE(back.samples.size() == r.samples.size());
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    CHECK(back.samples[i].pressure == r.samples[i].pressure);
    CHECK(back.samples[i].filling_factor == r.samples[i].filling_factor);
    CHECK(back.samples[i].coordination == r.samples[i].coordination);
  }
  CHECK_FALSE(run_from_text(text, "key-B", back));                       // other material/seed/version
  CHECK_FALSE(run_from_text(text.substr(0, text.size() / 2), "key-A", back));  // truncated (no "# end")
}

TEST_CASE("table build: phi bins average per seed, then over seeds") {
  RunRecord a, b;
  for (double p : {10.0, 20.0}) {
    experiments::IsotropicSample x;
    x.filling_factor = 0.305;
    x.pressure = p;
    a.samples.push_back(x);
  }
  experiments::IsotropicSample y;
  y.filling_factor = 0.303;
  y.pressure = 35.0;
  b.samples.push_back(y);
  const auto bins = bin_strength({a, b}, 0.01);
  REQUIRE(bins.size() == 1);
  CHECK(bins[0].seeds == 2);
  CHECK(bins[0].samples == 3);
  CHECK_REL(bins[0].pressure, 25.0, 1e-14);  // mean of the seed means 15 and 35
  CHECK_REL(bins[0].sigma, 10.0, 1e-14);     // sd 14.142 / sqrt(2)
  CHECK_REL(bins[0].phi, 0.304, 1e-14);
}

TEST_CASE("table build: assembled table recovers a known Sigma(phi) within its band") {
  const sirono::StrengthParams sp{1000.0, 0.05, 0.6, 0.8, 1.0};
  std::vector<RunRecord> runs;
  for (std::uint64_t s = 1; s <= 3; ++s) runs.push_back(synthetic_run(s, sp, 0.05));
  BuildConfig c;
  c.seeds = 3;
  c.grains = 100;
  const BuildResult br = assemble_from_runs(c, runs);
  const Table& t = br.table;
  t.validate();
  // Load-bearing range: the first bin above phi 0.12 to the last sample. The onset test is statistical (mean > 2 sigma
  // in two consecutive bins, sigma from 3 seeds); one noise bin below the onset may pass it, hence 0.105.
  CHECK(br.valid_phi_min > 0.105);
  CHECK(br.valid_phi_min < 0.135);
  CHECK(br.valid_phi_max > 0.44);
  const Quantity& q = t.at("compressive_strength");
  CHECK(q.below == RangePolicy::clamp);
  CHECK(q.above == RangePolicy::inf);
  CHECK(t.phi.front() <= 0.0100001);
  CHECK(t.phi.back() >= 0.7399999);
  int pulls_ok = 0, n = 0;
  for (double phi : {0.15, 0.2, 0.25, 0.3, 0.35, 0.4}) {
    const auto e = evaluate(t, q, phi);
    const double truth = sirono::branch(sp, phi);
    ++n;
    if (std::abs(e.value - truth) <= 3.0 * e.sigma) ++pulls_ok;
    // 3 seeds x ~400 samples with 5 % scatter: the band is a few per cent, not wider than 10 %.
    CHECK(e.sigma < 0.1 * e.value);
    CHECK(e.sigma > 0.0);
  }
  CHECK(pulls_ok == n);
  // Non-decreasing, clamped below, flagged outside.
  for (std::size_t i = 1; i < q.values.size(); ++i) CHECK(q.values[i] >= q.values[i - 1]);
  CHECK(q.values.front() == evaluate(t, q, br.valid_phi_min).value);
  CHECK(q.flags.front() == static_cast<std::uint8_t>(PointFlag::extrapolated));
  CHECK(q.flags.back() == static_cast<std::uint8_t>(PointFlag::extrapolated));
  // Fits written: free (table), miluphcuda-safe (constraints hold), low/high-density power laws.
  const FitRecord* safe = nullptr;
  for (const auto& f : t.fits)
    if (f.name == "sirono_geretshauser") safe = &f;
  REQUIRE(safe != nullptr);
  CHECK(safe->value("phi0") < 0.125);
  CHECK(safe->value("phimax") > 0.58);
  CHECK(t.fits.size() == 7);  // + tensile, bulk modulus, sound speed power laws
  // The coordination number follows the linear synthetic law inside the range.
  CHECK_REL(evaluate(t, t.at("coordination_number"), 0.3).value, 2.0 + 5.0 * 0.3, 0.02);
  // Raw samples with P > 0 are kept with their seeds.
  bool raw = false;
  for (const auto& ss : t.provenance.samples)
    if (ss.quantity == "compressive_strength") raw = !ss.phi.empty() && ss.seed.size() == ss.phi.size();
  CHECK(raw);
  CHECK(t.provenance.seeds.size() == 3);
}

TEST_CASE("table build: probes give T, K, c_s power laws and Y = sqrt(T Sigma)") {
  const sirono::StrengthParams sp{1000.0, 0.05, 0.6, 0.8, 1.0};
  std::vector<RunRecord> runs;
  for (std::uint64_t s = 1; s <= 3; ++s) runs.push_back(synthetic_run(s, sp, 0.05));
  BuildConfig c;
  c.seeds = 3;
  c.grains = 100;
  const Table t = assemble_from_runs(c, runs).table;
  const auto check_law = [&](const std::string& q, double a, double n_exp) {
    const Quantity& qq = t.at(q);
    CHECK_REL(qq.valid_phi_min, 0.2, 1e-12);
    CHECK_REL(qq.valid_phi_max, 0.4, 1e-12);
    for (double phi : {0.22, 0.3, 0.38}) {
      const auto e = evaluate(t, qq, phi);
      const double truth = a * std::pow(phi / 0.3, n_exp);
      CHECK_MESSAGE(std::abs(e.value - truth) <= 3.0 * e.sigma, q << " at " << phi << ": " << e.value << " +- " << e.sigma
                                                                    << " vs " << truth);
      CHECK(e.sigma < 0.05 * e.value);  // 15 points with 3 % scatter
    }
  };
  check_law("tensile_strength", 300.0, 3.0);
  check_law("bulk_modulus", 1e5, 4.0);
  check_law("sound_speed", 30.0, 1.0);
  CHECK(!t.at("tensile_strength").sign_convention.empty());
  const Quantity& y = t.at("shear_strength");
  for (std::size_t i = 0; i < t.phi.size(); i += 17)
    CHECK_REL(y.values[i], std::sqrt(t.at("tensile_strength").values[i] * t.at("compressive_strength").values[i]), 1e-14);
  // The miluphcuda snippet can be written from the safe Sirono fit and the K power law.
  const FitRecord* sf = nullptr;
  const FitRecord* kf = nullptr;
  for (const auto& f : t.fits) {
    if (f.name == "sirono_geretshauser") sf = &f;
    if (f.name == "bulk_modulus_power_law") kf = &f;
  }
  REQUIRE(sf != nullptr);
  REQUIRE(kf != nullptr);
  CHECK_REL(kf->value("n"), 4.0, 0.1);
  const std::string cfg = miluphcuda_sirono_cfg(sirono_parameters(*sf, *kf, 2000.0));
  CHECK(cfg.find("porsirono_K_0 = ") != std::string::npos);
  CHECK(cfg.find("porsirono_gamma_K = ") != std::string::npos);
}
