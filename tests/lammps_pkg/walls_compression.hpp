#pragma once
// The wall compression check of tests/lammps_pkg/test_walls_compression.cpp (default suite, short) and
// tests/validation/test_lammps_pkg_walls.cpp (a longer run): `compress` between wall grains of a BPCA cake (open
// boundaries) on the embedded engine, on a one-ulp control of it and on LAMMPS with pair_style dustcake
// (lammps::run_compress with RunOptions::package: the deck `--engine lammps` writes), sample by sample. LAMMPS
// samples at the engine's steps and applies its stop rule (the deck writes a frame at each sample step the
// embedded rule picks), so the samples are the engine's to round-off growth: grains with several contacts sum
// their forces in another order in the two codes. The bound is measured: LAMMPS must stay within 10 x the
// control's drift (and 1e-12 where the control stays below).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "dustcake/aggregate/builders.hpp"
#include "dustcake/experiments/embedded.hpp"
#include "dustcake/lammps/experiments.hpp"

namespace dustcake::test {

struct WallDiff {
  double pressure = 0;        ///< max |dP| / max |P| (P from the filtered force, the reported one)
  double force_mean = 0;      ///< max |dF_mean| / max |F_mean|
  double filling_factor = 0;  ///< max |d phi| / max phi
  double time = 0;            ///< max |dt| / t
  long contacts = 0;          ///< max |d contacts| (grain-grain and wall)
  long samples = 0;           ///< |difference of the sample counts| (the samples compared: the common ones)
};

inline WallDiff wall_diff(const experiments::WallRun& a, const experiments::WallRun& b) {
  WallDiff d;
  const std::size_t n = std::min(a.samples.size(), b.samples.size());
  d.samples = std::labs(static_cast<long>(a.samples.size()) - static_cast<long>(b.samples.size()));
  double pmax = 0, fmax = 0, phimax = 0;
  for (const auto& s : a.samples) {
    pmax = std::max(pmax, std::abs(s.pressure));
    fmax = std::max(fmax, std::abs(s.force_mean));
    phimax = std::max(phimax, s.filling_factor);
  }
  REQUIRE(pmax > 0);
  REQUIRE(fmax > 0);
  for (std::size_t k = 0; k < n; ++k) {
    const auto &x = a.samples[k], &y = b.samples[k];
    d.pressure = std::max(d.pressure, std::abs(x.pressure - y.pressure) / pmax);
    d.force_mean = std::max(d.force_mean, std::abs(x.force_mean - y.force_mean) / fmax);
    d.filling_factor = std::max(d.filling_factor, std::abs(x.filling_factor - y.filling_factor) / phimax);
    d.time = std::max(d.time, std::abs(x.time - y.time) / x.time);
    d.contacts = std::max({d.contacts, std::abs(x.contacts - y.contacts), std::abs(x.wall_contacts - y.wall_contacts)});
  }
  return d;
}

/// Compresses a `grains`-grain BPCA cake (silica-pd08, 0.6 um, seed 3, the paper's model) at `speed` until
/// `max_pressure` or `max_compression`, between wall grains or flat walls (fix wall/dustcake), the curve started at
/// `start_contacts` wall contacts, the walls `wall_gap` from the nearest grain surfaces; 1 rank.
inline void run_walls_compression_check(const std::string& lmp, std::size_t grains, double speed, double max_pressure,
                                        double max_compression,
                                        experiments::WallKind walls = experiments::WallKind::grains,
                                        int start_contacts = 5, double wall_gap = 0) {
  aggregate::BuildOptions o;
  o.kind = aggregate::Kind::bpca;
  o.grains = grains;
  o.radius = 0.6e-6;
  o.material = "silica-pd08";
  o.seed = 3;
  const aggregate::Aggregate cake = aggregate::build(o);
  experiments::CompressSetup s;
  s.wall_speed = speed;
  s.max_pressure = max_pressure;
  s.max_compression = max_compression;
  s.walls = walls;
  s.start_contacts = start_contacts;
  s.wall_gap = wall_gap;
  experiments::RunControl rc;
  rc.progress = false;
  experiments::EmbeddedEngine emb;
  const auto E = emb.compress_walls(cake, s, rc, {}, "");
  REQUIRE(E.samples.size() > 10);
  // Control: every coordinate one ulp up.
  aggregate::Aggregate moved = cake;
  for (auto& x : moved.position)
    for (int k = 0; k < 3; ++k) x[k] = std::nextafter(x[k], 1e300);
  const auto C = emb.compress_walls(moved, s, rc, {}, "");
  const WallDiff dc = wall_diff(E, C);
  MESSAGE(grains << " grains, " << experiments::to_string(walls) << " walls, " << E.samples.size() << " samples, " << E.info.steps << " steps (dt " << E.info.dt
                 << " s), phi " << E.samples.front().filling_factor << " .. " << E.samples.back().filling_factor
                 << ", P up to " << E.samples.back().pressure << " Pa, stop: " << E.info.stop_reason
                 << "; control (engine, one ulp moved): dP " << dc.pressure << ", dF_mean " << dc.force_mean
                 << ", dphi " << dc.filling_factor << ", d contacts " << dc.contacts << ", d samples "
                 << dc.samples);
  // A run so long that one ulp already parts the control by percents would bound nothing: the check needs a
  // control that stays close.
  REQUIRE(std::max(dc.pressure, dc.force_mean) < 1e-2);
  const double bound = std::max(10.0 * std::max(dc.pressure, dc.force_mean), 1e-12);
  const auto dir = std::filesystem::temp_directory_path() / ("dustcake-pkg-walls-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  lammps::RunOptions ro;
  ro.lmp = lmp;
  ro.package = true;
  const auto L = lammps::run_compress(cake, s, ro, dir.string());
  // Where the control keeps the engine's samples (the start step, the stop), LAMMPS keeps them too; on a long
  // run the control may start or stop elsewhere, and the samples are compared where both have them.
  if (dc.samples == 0 && C.info.steps == E.info.steps) {
    CHECK(L.info.steps == E.info.steps);
    CHECK(L.info.stop_reason == E.info.stop_reason);
  }
  const WallDiff d = wall_diff(E, L);
  MESSAGE("LAMMPS - engine: dP " << d.pressure << ", dF_mean " << d.force_mean << ", dphi " << d.filling_factor
                                 << ", d time " << d.time << ", d contacts " << d.contacts << ", d samples " << d.samples
                                 << " (bound " << bound << ")");
  CHECK(d.samples <= 10 * dc.samples);
  // The samples are taken at the same steps: the times part only by the engine's accumulated t += dt against
  // LAMMPS's step x dt, a rounding per step.
  CHECK(d.time <= static_cast<double>(E.info.steps) * 2.3e-16);
  CHECK(d.pressure <= bound);
  CHECK(d.force_mean <= bound);
  CHECK(d.filling_factor <= std::max(10.0 * dc.filling_factor, 1e-12));
  CHECK(d.contacts <= std::max(10 * dc.contacts, 0L));
  if (!std::getenv("DUSTCAKE_KEEP_PROBES")) std::filesystem::remove_all(dir);
}

}  // namespace dustcake::test
