#pragma once
// The forks of the live state (the expansion probe, tension, shear, their half-rate runs and zero-strain control,
// the +/- moduli probes, their halved set and held control) on LAMMPS against the embedded engine, from the same
// periodic-box compression: tests/lammps_pkg/test_live_forks.cpp (default suite, ~100 grains, short forks) and
// tests/validation/test_lammps_pkg_forks.cpp (longer). LAMMPS writes a restart at the probe's sample (fix
// dustcake/resume: with the forces), each fork is a LAMMPS run from it, and its record goes through the same
// analysis as the embedded fork's (experiments::fork_probe). The two compressions part by round-off growth before
// the fork, so the forks are compared against a control: the embedded engine from the same cake with every
// coordinate moved by one ulp; LAMMPS must stay within 10 x the control's difference, quantity by quantity.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>
#include <unistd.h>

#include "dustcake/experiments/common.hpp"
#include "dustcake/experiments/embedded.hpp"
#include "dustcake/lammps/engine.hpp"
#include "dustcake/lammps/experiments.hpp"
#include "dustcake/tables/build.hpp"
#include "dustcake/tables/initial.hpp"

namespace dustcake::test {

/// Largest differences between two probes' forks: the stress series of every fork record (max |d sigma_kk| over
/// the samples, relative to the compression pressure at the fork) and the measured figures (relative).
/// The peaks are samples of the series (bounded with it); the moduli are least-squares slopes of the series (the
/// series' bound carried through each slope: moduli_gain).
struct ForkDiff {
  double series = 0;    ///< stress diagonal of every record, / |P| at the fork
  double tension = 0, shear = 0, tension_half = 0, shear_half = 0;  ///< peak stresses, / |P| at the fork
  double bulk = 0, shear_modulus = 0, bulk_half = 0, unloading = 0;  ///< K, G, K(half), K unloading, relative
  double expansion_K = 0;  ///< the expansion probe's unloading K, relative
  double peaks() const { return std::max({tension, shear, tension_half, shear_half}); }
  double moduli() const { return std::max({bulk, shear_modulus, bulk_half, unloading, expansion_K}); }
  std::size_t records = 0, samples = 0;
  bool flags_equal = true;  ///< the peak-passed (strength, not lower bound) flags and sample counts agree
};

inline double rel(double a, double b) {
  const double s = std::max(std::abs(a), std::abs(b));
  return s > 0 ? std::abs(a - b) / s : 0.0;
}

/// How much a least-squares slope over the abscissae x can move when every ordinate moves by at most 1:
/// |db| <= sum |x_i - mean x| / sum (x_i - mean x)^2.
inline double slope_gain(const std::vector<double>& x) {
  if (x.size() < 2) return 0;
  double m = 0;
  for (double v : x) m += v;
  m /= static_cast<double>(x.size());
  double a = 0, q = 0;
  for (double v : x) {
    a += std::abs(v - m);
    q += (v - m) * (v - m);
  }
  return q > 0 ? a / q : 0;
}

/// The moduli's bounds from the series': a stress series within dS per sample moves a modulus by at most
/// dS x slope_gain of its abscissae (the expansion's 3 ln(1 + e) over the modulus window; a +/- pair's antisymmetric
/// strain, x 1/2 for the shear), relative to the modulus.
struct ModuliGain {
  double bulk = 0, shear = 0, bulk_half = 0, unloading = 0, expansion = 0;  ///< [1/Pa] relative change per Pa of dS
};
inline ModuliGain moduli_gain(const experiments::ProbeResult& a, double modulus_strain) {
  ModuliGain g;
  std::vector<double> xe;
  for (const auto& c : a.curve)
    if (c.strain <= modulus_strain) xe.push_back(3.0 * std::log1p(c.strain));
  g.expansion = slope_gain(xe) / std::abs(a.bulk_modulus);
  auto pair = [&a](const experiments::LiveModulusPair& p, bool shear, bool antisymmetric) {
    const auto& P = p.plus_record.samples;
    const auto& M = p.minus_record.samples;
    std::vector<double> x;
    for (std::size_t k = 0; k < std::min(P.size(), M.size()); ++k) {
      auto e = [&](const experiments::IsotropicSample& s) {
        return shear ? s.axis_strain[p.plan.control_axis] : 3.0 * std::log1p(s.strain);
      };
      x.push_back(antisymmetric ? 0.5 * (e(P[k]) - e(M[k])) : e(P[k]));
    }
    const double m = antisymmetric ? p.modulus : p.plus;
    // antisymmetric: y = (dS+ - dS-)/2, within dS; one-sided: dS+ minus the control's, within 2 dS
    double gain = slope_gain(x);
    if (p.plan.hold_steps > 0) {
      // Ramp and hold: the plateau sum y / sum x over the window finish_live_modulus reads (the second half of the
      // held samples of the pair and the control), moved by at most (window samples) / |sum x| per Pa of dS.
      const std::size_t n = std::min({P.size(), M.size(), a.moduli.control.samples.size()});
      const std::size_t h0 = std::max(p.plus_record.hold_from, p.minus_record.hold_from);
      REQUIRE(h0 > 0);
      REQUIRE(h0 + 2 <= n);
      const std::size_t from = std::min(h0 + (n - h0) / 2, n - 2);
      double sx = 0;
      for (std::size_t k = from; k < n; ++k) sx += x[k];
      REQUIRE(sx != 0);
      gain = static_cast<double>(n - from) / std::abs(sx);
    }
    return (antisymmetric ? 1.0 : 2.0) * (shear ? 0.5 : 1.0) * gain / std::abs(m);
  };
  g.bulk = pair(a.moduli.bulk, false, true);
  g.shear = pair(a.moduli.shear, true, true);
  g.bulk_half = pair(a.moduli.bulk_half, false, true);
  g.unloading = pair(a.moduli.bulk, false, false);
  return g;
}

inline ForkDiff fork_diff(const experiments::ProbeResult& a, const experiments::ProbeResult& b) {
  ForkDiff d;
  const double P = std::abs(a.pressure);
  REQUIRE(P > 0);
  auto series = [&](const experiments::DeformRecord& x, const experiments::DeformRecord& y) {
    if (x.samples.size() != y.samples.size()) d.flags_equal = false;
    const std::size_t n = std::min(x.samples.size(), y.samples.size());
    for (std::size_t k = 0; k < n; ++k)
      for (int i = 0; i < 3; ++i) d.series = std::max(d.series, std::abs(x.samples[k].stress[i] - y.samples[k].stress[i]) / P);
    ++d.records;
    d.samples += n;
  };
  {
    experiments::DeformRecord x, y;
    x.samples = a.curve;
    y.samples = b.curve;
    series(x, y);
  }
  d.expansion_K = rel(a.bulk_modulus, b.bulk_modulus);
  const auto &sa = a.strength, &sb = b.strength;
  REQUIRE(sa.run);
  REQUIRE(sb.run);
  for (auto [x, y, out] : {std::tuple{&sa.tension, &sb.tension, &d.tension}, std::tuple{&sa.shear, &sb.shear, &d.shear},
                           std::tuple{&sa.tension_half, &sb.tension_half, &d.tension_half},
                           std::tuple{&sa.shear_half, &sb.shear_half, &d.shear_half}}) {
    series(x->record, y->record);
    *out = std::abs(x->peak_stress - y->peak_stress) / P;
    if (x->peak_passed != y->peak_passed) d.flags_equal = false;
  }
  series(sa.control.record, sb.control.record);
  const auto &ma = a.moduli, &mb = b.moduli;
  REQUIRE(ma.run);
  REQUIRE(mb.run);
  for (auto [x, y] : {std::pair{&ma.bulk, &mb.bulk}, std::pair{&ma.shear, &mb.shear}, std::pair{&ma.bulk_half, &mb.bulk_half},
                      std::pair{&ma.shear_half, &mb.shear_half}}) {
    series(x->plus_record, y->plus_record);
    series(x->minus_record, y->minus_record);
  }
  series(ma.control, mb.control);
  d.bulk = rel(ma.bulk.modulus, mb.bulk.modulus);
  d.shear_modulus = rel(ma.shear.modulus, mb.shear.modulus);
  d.bulk_half = rel(ma.bulk_half.modulus, mb.bulk_half.modulus);
  d.unloading = rel(ma.bulk.plus, mb.bulk.plus);
  return d;
}

inline std::string describe(const ForkDiff& d) {
  std::ostringstream os;
  os << "series " << d.series << " (" << d.records << " records, " << d.samples << " samples), T " << d.tension << ", Y "
     << d.shear << ", T/2 " << d.tension_half << ", Y/2 " << d.shear_half << ", K " << d.bulk << ", G " << d.shear_modulus
     << ", K/2 " << d.bulk_half << ", K+ " << d.unloading << ", K(expansion) " << d.expansion_K << " (peaks "
     << d.peaks() << ", moduli " << d.moduli() << ")";
  return os.str();
}

/// A `grains`-grain RBD cake of the campaign (silica-pd08, 0.6 um, seed 1, the paper's model) compressed at
/// `rate_factor` x the campaign's strain rate in samples of `sample_steps` steps; one probe at the filling factor of
/// about `probe_sample` samples in, with every fork at `fork_rate_factor` x the compression's strain rate, each to
/// `fork_strain` (strength; the expansion to 4 x it) / `amplitude` (moduli).
/// The compression stops two samples after the probe. hold_time > 0: the moduli a ramp and hold (held this long after
/// the ramp, LiveModulusSetup::hold_time), read on the held plateau.
inline void run_live_fork_check(const std::string& lmp, std::size_t grains, long sample_steps, double rate_factor,
                                int probe_sample, double fork_strain, double amplitude, double fork_rate_factor,
                                double hold_time = 0) {
  const Material mat = find_material("silica-pd08");
  const double r0 = 0.6e-6;
  const aggregate::Aggregate cake = tables::campaign_aggregate("rbd", mat.name, r0, grains, 1);
  const nbody::PeriodicBox box = experiments::isotropic_initial_box(cake);
  const double L0 = box.length().mean();
  const double vol = experiments::grain_volume(cake.radius);
  experiments::IsotropicSetup s;
  s.model = nbody::preset_for("default", mat);
  const double rate = rate_factor * tables::campaign_strain_rate(mat, r0);
  s.edge_speed = rate * L0;
  s.sample_steps = sample_steps;
  s.max_filling_factor = 0.7;
  s.max_pressure = 1e11;
  const double dt = experiments::engine_timestep(cake, s.model, s.dt_fraction, {mat});
  // The probe half a sample before the sample probe_sample ends (the fork's sample is probe_sample either way).
  const double t_probe = dt * static_cast<double>(sample_steps) * (probe_sample - 0.5);
  const double q = vol / (box.volume() * std::pow(1.0 - s.edge_speed * t_probe / L0, 3));
  s.max_time = dt * static_cast<double>((probe_sample + 2) * sample_steps) * (1.0 - 1e-9);
  s.probe_phi = {q};
  s.probe.max_strain = 4.0 * fork_strain;
  s.probe.modulus_strain = fork_strain;
  s.probe.sample_steps = 0;
  s.probe.smoothing_strain = 0;
  s.strength.phi = {q};
  s.strength.strain_rate = fork_rate_factor * rate;
  s.strength.max_strain = fork_strain;
  s.strength.min_strain = 0.25 * fork_strain;
  s.strength.smoothing_strain = 0.05 * fork_strain;
  s.moduli.phi = {q};
  s.moduli.amplitude = amplitude;
  s.moduli.strain_rate = fork_rate_factor * rate;
  s.moduli.samples = 10;
  s.moduli.hold_time = hold_time;
  experiments::RunControl rc;
  rc.progress = false;
  experiments::EmbeddedEngine emb;
  const auto E = emb.compress_box(cake, s, rc, {}, "").result;
  REQUIRE(E.probes.size() == 1);
  aggregate::Aggregate moved = cake;
  for (auto& x : moved.position)
    for (int k = 0; k < 3; ++k) x[k] = std::nextafter(x[k], 1e300);
  const auto C = emb.compress_box(moved, s, rc, {}, "").result;
  REQUIRE(C.probes.size() == 1);
  const ForkDiff dc = fork_diff(E.probes[0], C.probes[0]);
  const auto& ep = E.probes[0];
  MESSAGE(grains << " grains, probe at phi " << ep.filling_factor << " (P " << ep.pressure << " Pa, Z " << ep.coordination
                 << "): T " << ep.strength.tension.peak_stress << " Pa (passed " << ep.strength.tension.peak_passed << "), Y "
                 << ep.strength.shear.peak_stress << " Pa, K " << ep.moduli.bulk.modulus << " Pa, G "
                 << ep.moduli.shear.modulus << " Pa, K(expansion) " << ep.bulk_modulus << " Pa, fork steps "
                 << ep.strength.tension.record.steps << " / " << ep.moduli.steps);
  MESSAGE("control (engine, one ulp moved): " << describe(dc));
  const auto dir = std::filesystem::temp_directory_path() / ("dustcake-pkg-forks-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  lammps::EngineOptions eo;
  eo.run.lmp = lmp;
  eo.root = dir.string();
  lammps::LammpsEngine lam(eo);
  const auto L = lam.compress_box(cake, s, rc, {}, "seed1").result;
  REQUIRE(L.probes.size() == 1);
  CHECK(L.samples.size() == E.samples.size());
  const ForkDiff d = fork_diff(E.probes[0], L.probes[0]);
  MESSAGE("LAMMPS - engine: " << describe(d));
  if (hold_time > 0) {  // the same hold on both engines: held from the same sample, as long
    const auto &me = E.probes[0].moduli, &ml = L.probes[0].moduli;
    MESSAGE("ramp and hold: engine K " << me.bulk.modulus << " G " << me.shear.modulus << " Pa, LAMMPS K "
            << ml.bulk.modulus << " G " << ml.shear.modulus << " Pa; held " << ml.hold_time << " s from sample "
            << ml.bulk.plus_record.hold_from << " of " << ml.bulk.plus_record.samples.size());
    CHECK(ml.hold_time == me.hold_time);
    for (auto [x, y] : {std::pair{&ml.bulk, &me.bulk}, std::pair{&ml.shear, &me.shear},
                        std::pair{&ml.bulk_half, &me.bulk_half}, std::pair{&ml.shear_half, &me.shear_half}})
      for (auto [u, v] : {std::pair{&x->plus_record, &y->plus_record}, std::pair{&x->minus_record, &y->minus_record}}) {
        CHECK(u->hold_from > 0);
        CHECK(u->hold_from == v->hold_from);
        CHECK(u->stop_reason == "hold time reached");
        CHECK(u->stop_reason == v->stop_reason);
        for (std::size_t k = u->hold_from; k < u->samples.size(); ++k) CHECK(u->samples[k].lengths == u->samples[u->hold_from - 1].lengths);
      }
  }
  // The snapshot at the probe (the pulse's start): LAMMPS's frame written with the restart against the engine's
  // periodic_snapshot: the same JKR contacts, positions (minimum image) within 10 x the control's.
  {
    const auto &es = E.probes[0].snapshot, &cs = C.probes[0].snapshot, &ls = L.probes[0].snapshot;
    REQUIRE(ls.size() == es.size());
    auto dx = [](const aggregate::Aggregate& a, const aggregate::Aggregate& b) {
      double m = 0;
      const Eigen::Vector3d Lb = a.box_hi - a.box_lo;
      for (std::size_t i = 0; i < a.size(); ++i)
        for (int k = 0; k < 3; ++k) {
          double v = b.position[i][k] - a.position[i][k];
          v -= Lb[k] * std::round(v / Lb[k]);
          m = std::max(m, std::abs(v));
        }
      return m;
    };
    const double dpos = dx(es, ls), cpos = dx(es, cs);
    MESSAGE("probe snapshot: " << ls.contacts.size() << " contacts (engine " << es.contacts.size() << "), positions "
                               << dpos << " m (control " << cpos << " m), box " << (ls.box_hi - es.box_hi).norm() << " m");
    CHECK(ls.contacts == es.contacts);
    CHECK(ls.periodic == es.periodic);
    CHECK(dpos <= std::max(10.0 * cpos, 1e-20));
    for (int k = 0; k < 3; ++k) {
      CHECK(std::abs(ls.box_lo[k] - es.box_lo[k]) <= 1e-12 * (es.box_hi[k] - es.box_lo[k]));
      CHECK(std::abs(ls.box_hi[k] - es.box_hi[k]) <= 1e-12 * (es.box_hi[k] - es.box_lo[k]));
    }
  }
  auto bound = [](double control) { return std::max(10.0 * control, 1e-12); };
  CHECK(d.flags_equal);
  CHECK(d.records == dc.records);
  CHECK(d.series <= bound(dc.series));
  CHECK(d.peaks() <= bound(dc.series));
  // The moduli are least-squares slopes of the series: the series' bound (in Pa) carried through each slope.
  const ModuliGain g = moduli_gain(E.probes[0], s.probe.modulus_strain);
  const double dS = bound(dc.series) * std::abs(ep.pressure);
  MESSAGE("moduli bounds from the series: K " << dS * g.bulk << ", G " << dS * g.shear << ", K/2 " << dS * g.bulk_half
                                              << ", K+ " << dS * g.unloading << ", K(expansion) " << dS * g.expansion);
  CHECK(d.bulk <= std::max(dS * g.bulk, 1e-12));
  CHECK(d.shear_modulus <= std::max(dS * g.shear, 1e-12));
  CHECK(d.bulk_half <= std::max(dS * g.bulk_half, 1e-12));
  CHECK(d.unloading <= std::max(dS * g.unloading, 1e-12));
  CHECK(d.expansion_K <= std::max(dS * g.expansion, 1e-12));
  // The same runs read back by the parse-only mode (runs made elsewhere): the same result, bit for bit.
  lammps::EngineOptions po = eo;
  po.run.parse_only = true;
  lammps::LammpsEngine parsed(po);
  const auto R = parsed.compress_box(cake, s, rc, {}, "seed1").result;
  REQUIRE(R.probes.size() == 1);
  const ForkDiff dp = fork_diff(L.probes[0], R.probes[0]);
  CHECK(dp.flags_equal);
  CHECK(dp.series == 0.0);
  CHECK(dp.tension == 0.0);
  CHECK(dp.bulk == 0.0);
  CHECK(dp.shear_modulus == 0.0);
  if (!std::getenv("DUSTCAKE_KEEP_PROBES")) std::filesystem::remove_all(dir);
}

}  // namespace dustcake::test
