#pragma once
// The periodic-box compression check of tests/lammps_pkg/test_periodic_compression.cpp (default suite, short)
// and tests/validation/test_lammps_pkg_compression.cpp (a longer run): the embedded engine, a one-ulp control
// of it, and LAMMPS with pair_style dustcake on 1 and 2 ranks, sample by sample.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <unistd.h>

#include "dustcake/experiments/embedded.hpp"
#include "dustcake/lammps/experiments.hpp"
#include "dustcake/tables/build.hpp"
#include "dustcake/tables/initial.hpp"

namespace dustcake::test {

struct BoxDiff {
  double pressure = 0;      ///< max |dP| / max |P| over the samples
  double stress = 0;        ///< max |d sigma_kk| / max |P|
  double edge = 0;          ///< max |d edge| / edge
  double coordination = 0;  ///< max |dZ|
  std::size_t samples = 0;
};

inline BoxDiff box_diff(const experiments::IsotropicResult& a, const experiments::IsotropicResult& b) {
  BoxDiff d;
  REQUIRE(a.samples.size() == b.samples.size());
  double pmax = 0;
  for (const auto& s : a.samples) pmax = std::max(pmax, std::abs(s.pressure));
  REQUIRE(pmax > 0);
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    const auto &x = a.samples[k], &y = b.samples[k];
    d.pressure = std::max(d.pressure, std::abs(x.pressure - y.pressure) / pmax);
    // (The embedded isotropic run records no stress diagonal, only its mean: compared where it has one.)
    if (x.stress.squaredNorm() > 0)
      for (int i = 0; i < 3; ++i) d.stress = std::max(d.stress, std::abs(x.stress[i] - y.stress[i]) / pmax);
    d.edge = std::max(d.edge, std::abs(x.edge - y.edge) / x.edge);
    d.coordination = std::max(d.coordination, std::abs(x.coordination - y.coordination));
  }
  d.samples = a.samples.size();
  return d;
}

/// Compresses a `grains`-grain RBD cake of the campaign (silica-pd08, 0.6 um, seed 1, the campaign's model:
/// the paper's) for `samples` samples of `sample_steps` steps at `rate_factor` x the campaign's strain rate.
inline void run_periodic_compression_check(const std::string& lmp, std::size_t grains, int samples, long sample_steps,
                                           double rate_factor) {
  const Material mat = find_material("silica-pd08");
  const double r0 = 0.6e-6;
  const aggregate::Aggregate cake = tables::campaign_aggregate("rbd", mat.name, r0, grains, 1);
  const nbody::PeriodicBox box = experiments::isotropic_initial_box(cake);
  experiments::IsotropicSetup s;
  s.model = nbody::preset_for("default", mat);
  s.edge_speed = rate_factor * tables::campaign_strain_rate(mat, r0) * box.length().mean();
  s.sample_steps = sample_steps;
  s.max_filling_factor = 0.7;
  s.max_pressure = 1e11;
  const double dt = experiments::engine_timestep(cake, s.model, s.dt_fraction, {mat});
  s.max_time = dt * static_cast<double>(samples * sample_steps) * (1.0 - 1e-9);
  experiments::RunControl rc;
  rc.progress = false;
  experiments::EmbeddedEngine emb;
  const auto E = emb.compress_box(cake, s, rc, {}, "").result;
  // Control: every coordinate one ulp up (wrapped back into the box where it leaves it).
  aggregate::Aggregate moved = cake;
  for (auto& x : moved.position)
    for (int k = 0; k < 3; ++k) x[k] = std::nextafter(x[k], 1e300);
  const auto C = emb.compress_box(moved, s, rc, {}, "").result;
  const BoxDiff dc = box_diff(E, C);
  MESSAGE(grains << " grains, " << E.samples.size() << " samples of " << sample_steps << " steps (dt " << E.dt
                 << " s), phi " << E.samples.front().filling_factor << " .. " << E.samples.back().filling_factor
                 << ", P up to " << E.samples.back().pressure << " Pa, Z " << E.samples.front().coordination << " .. "
                 << E.samples.back().coordination << "; control (engine, one ulp moved): dP " << dc.pressure
                 << ", d sigma " << dc.stress << ", dZ " << dc.coordination);
  const double bound = std::max(10.0 * std::max(dc.pressure, dc.stress), 1e-12);
  const auto dir = std::filesystem::temp_directory_path() / ("dustcake-pkg-box-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  experiments::IsotropicResult L1;
  for (int ranks : {1, 2}) {
    CAPTURE(ranks);
    lammps::RunOptions ro;
    ro.lmp = lmp;
    ro.ranks = ranks;
    ro.package = true;
    std::string run_name = "r";  // (not "r" + std::to_string(ranks): GCC 12's false -Wrestrict, PR 105329)
    run_name += std::to_string(ranks);
    const auto L = lammps::run_isotropic(cake, s, ro, (dir / run_name).string());
    CHECK(L.samples.size() == E.samples.size());
    if (L.samples.size() != E.samples.size()) continue;
    const BoxDiff d = box_diff(E, L);
    MESSAGE(ranks << " rank(s): LAMMPS - engine: dP " << d.pressure << ", d sigma " << d.stress << ", d edge "
                  << d.edge << ", dZ " << d.coordination << " (bound " << bound << ")");
    CHECK(d.pressure <= bound);
    // The engine's edge is L <- L (L - v dt)/L, one rounding per step; LAMMPS's L0 (1 + e n dt) has none that
    // accumulates: the edges part by at most a rounding per step.
    CHECK(d.edge <= static_cast<double>(E.steps) * std::numeric_limits<double>::epsilon());
    CHECK(d.coordination <= std::max(10.0 * dc.coordination, 0.0));
    if (ranks == 1) {
      L1 = L;
    } else {
      const BoxDiff d12 = box_diff(L1, L);
      MESSAGE("2 ranks - 1 rank: dP " << d12.pressure << ", d sigma " << d12.stress << ", dZ " << d12.coordination);
      CHECK(d12.pressure <= bound);
      CHECK(d12.stress <= bound);
    }
  }
  if (!std::getenv("DUSTCAKE_KEEP_PROBES")) std::filesystem::remove_all(dir);
}

}  // namespace dustcake::test
