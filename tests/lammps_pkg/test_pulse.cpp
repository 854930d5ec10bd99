// The pulse speed with its paired zero-push control (experiments::measure_pulse) on LAMMPS with the package: the
// pushed grains and their unpushed twins in one deck (lammps::run_push, ResponseSpec::twins), against the embedded
// engine's lockstep pair on the same snapshot, and the same analysis (finish_pulse) for both.
//  * a probe snapshot of the campaign's cake: arrival times and the speed within 10 x a one-ulp control of the
//    engine (the snapshot with every coordinate moved by one ulp);
//  * the zero-push control: no grain arrives on LAMMPS (the twins stay bitwise equal);
//  * the opened sc lattice: the chain speed (PD08 eq. 4.29), as the embedded test of test_pulse_moduli.cpp.
#include <doctest/doctest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>

#include "dustcake/aggregate/builders.hpp"
#include "dustcake/contact/pair.hpp"
#include "dustcake/contact/waves.hpp"
#include "dustcake/experiments/embedded.hpp"
#include "dustcake/experiments/isotropic.hpp"
#include "dustcake/experiments/wave.hpp"
#include "dustcake/lammps/engine.hpp"
#include "dustcake/tables/build.hpp"
#include "dustcake/tables/initial.hpp"
#include "lammps_pkg/pkg_run.hpp"
#include "support/lattices.hpp"

using namespace dustcake;
using namespace dustcake::experiments;

namespace {

constexpr double r0 = 0.6e-6;

struct PulseDiff {
  double time = 0;      ///< max |dt| / t over the grains of the fitted bins that arrived in both
  double bin_time = 0;  ///< max |dt| / t over the fitted bins' medians
  double face_time = 0; ///< the same over the bins not fitted (the far face, outliers): reported
  double speed = 0;     ///< relative
  int arrived_only_one = 0;  ///< grains that arrived in one run only
  bool same_bins = true;     ///< the same bins arrived and fitted
};

PulseDiff pulse_diff(const PulseResult& a, const PulseResult& b) {
  PulseDiff d;
  REQUIRE(a.wave.grains.size() == b.wave.grains.size());
  REQUIRE(a.bins.size() == b.bins.size());
  const double bin = 2.0 * a.wave.monomer_radius;  // PulseSetup::bin's default (the tests use it)
  for (std::size_t k = 0; k < a.wave.grains.size(); ++k) {
    const auto &x = a.wave.grains[k], &y = b.wave.grains[k];
    REQUIRE(x.index == y.index);
    if ((x.time >= 0) != (y.time >= 0)) {
      ++d.arrived_only_one;
      continue;
    }
    const auto kb = static_cast<std::size_t>(x.distance / bin);
    if (x.time >= 0) {
      double& out = kb < a.bins.size() && a.bins[kb].fitted ? d.time : d.face_time;
      out = std::max(out, std::abs(x.time - y.time) / x.time);
    }
  }
  for (std::size_t k = 0; k < a.bins.size(); ++k) {
    if ((a.bins[k].time >= 0) != (b.bins[k].time >= 0) || a.bins[k].fitted != b.bins[k].fitted) d.same_bins = false;
    if (a.bins[k].time >= 0 && b.bins[k].time >= 0) {
      double& out = a.bins[k].fitted ? d.bin_time : d.face_time;
      out = std::max(out, std::abs(a.bins[k].time - b.bins[k].time) / a.bins[k].time);
    }
  }
  if (a.measured && b.measured) d.speed = std::abs(a.speed - b.speed) / a.speed;
  return d;
}

std::string describe(const PulseDiff& d) {
  std::ostringstream os;
  os << "arrival times " << d.time << ", bin medians " << d.bin_time << " (fitted bins), not fitted bins "
     << d.face_time << ", speed " << d.speed
     << ", grains arrived in one run only " << d.arrived_only_one;
  return os.str();
}

lammps::LammpsEngine engine_in(const std::string& lmp, const std::filesystem::path& dir) {
  lammps::EngineOptions eo;
  eo.run.lmp = lmp;
  eo.root = dir.string();
  return lammps::LammpsEngine(eo);
}

std::filesystem::path fresh_dir(const std::string& stem) {
  const auto dir = std::filesystem::temp_directory_path() / (stem + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

// A periodic nx x ny x nz sc lattice at spacing d (as tests/experiments/test_pulse_moduli.cpp).
aggregate::Aggregate lattice(int nx, int ny, int nz, double d) {
  return test::periodic_bonded_block(nx, ny, nz, d, r0, "silica-pd08");
}

}  // namespace

TEST_CASE("pair dustcake vs engine: the pulse with its paired zero-push control on a compressed cake's snapshot") {
  DUSTCAKE_REQUIRE_PKG_LMP(lmp);
  // The campaign's 100-grain cake (silica-pd08, 0.6 um, seed 1, the paper's model) compressed on the engine at 20 x
  // the campaign rate to phi 0.15; its snapshot there (periodic x, y, z with the contacts) is the pulse's start.
  const Material mat = find_material("silica-pd08");
  const aggregate::Aggregate cake = tables::campaign_aggregate("rbd", mat.name, r0, 100, 1);
  IsotropicSetup s;
  s.model = nbody::preset_for("default", mat);
  s.edge_speed = 20.0 * tables::campaign_strain_rate(mat, r0) * isotropic_initial_box(cake).length().mean();
  s.sample_steps = 40;
  s.max_filling_factor = 0.16;
  s.max_pressure = 1e11;
  s.snapshot_phi = {0.15};
  RunControl rc;
  rc.progress = false;
  EmbeddedEngine emb;
  const auto run = emb.compress_box(cake, s, rc, {}, "").result;
  REQUIRE(run.snapshots.size() == 1);
  const aggregate::Aggregate& snap = run.snapshots[0].cake;
  PulseSetup ps;
  ps.wave.model = s.model;
  ps.wave.force = tables::campaign_sound_force(mat, r0);
  const PulseResult E = measure_pulse(emb, snap, ps, "");
  // The control: the snapshot with every coordinate moved by one ulp, on the engine.
  aggregate::Aggregate moved = snap;
  for (auto& x : moved.position)
    for (int k = 0; k < 3; ++k) x[k] = std::nextafter(x[k], 1e300);
  const PulseResult C = measure_pulse(emb, moved, ps, "");
  const PulseDiff dc = pulse_diff(E, C);
  MESSAGE("engine: phi " << run.snapshots[0].filling_factor << ", " << snap.contacts.size() << " contacts; pulse "
                         << E.speed << " +- " << E.speed_sigma << " m/s (measured " << E.measured << "), "
                         << E.wave.responded << " of " << E.wave.grains.size() << " grains, " << E.bins_arrived
                         << " bins, " << E.wave.steps << " steps");
  MESSAGE("control (engine, one ulp moved): " << describe(dc));
  const auto dir = fresh_dir("dustcake-pkg-pulse");
  auto lam = engine_in(lmp, dir);
  const PulseResult L = measure_pulse(lam, snap, ps, "pulse");
  const PulseDiff d = pulse_diff(E, L);
  MESSAGE("LAMMPS: pulse " << L.speed << " +- " << L.speed_sigma << " m/s, " << L.wave.responded << " grains, "
                           << L.wave.steps << " steps; LAMMPS - engine: " << describe(d));
  REQUIRE(E.measured);
  CHECK(L.measured);
  auto bound = [](double control) { return std::max(10.0 * control, 1e-12); };
  CHECK(d.arrived_only_one <= std::max(10 * dc.arrived_only_one, 0));
  CHECK(d.same_bins);
  // The measurement is the fitted bins' median arrivals and the line through them: bounded. Single grains' arrivals
  // are reported, not bounded: a grain arriving after its bin's median through a slowly rising signal turns the
  // round-off of every step's force sums (LAMMPS) into more time than one initial ulp does (the control).
  CHECK(d.bin_time <= bound(dc.bin_time));
  CHECK(d.speed <= bound(dc.speed));
  // The bins not fitted (the far free face, outliers) are reported: their late arrivals, slow rises of the signal,
  // amplify round-off most; and with them the run's end (the stop rule waits for every bin's median).
  MESSAGE("steps: engine " << E.wave.steps << ", control " << C.wave.steps << ", LAMMPS " << L.wave.steps);
  // The same run read back by the parse-only mode: the same result, bit for bit.
  lammps::EngineOptions po;
  po.root = dir.string();
  po.run.parse_only = true;
  lammps::LammpsEngine parsed(po);
  const PulseResult R = measure_pulse(parsed, snap, ps, "pulse");
  CHECK(R.speed == L.speed);
  CHECK(R.wave.responded == L.wave.responded);
  // The zero-push control on LAMMPS, as long as the pushed run: the twins stay equal, no grain arrives.
  PulseSetup zero = ps;
  zero.wave.force = 0;
  zero.wave.duration = L.wave.simulated_time;
  const PulseResult Z = measure_pulse(lam, snap, zero, "zero");
  MESSAGE("zero push on LAMMPS: " << Z.wave.responded << " grains arrived over " << Z.wave.steps << " steps");
  CHECK(Z.wave.responded == 0);
  CHECK_FALSE(Z.measured);
  if (!std::getenv("DUSTCAKE_KEEP_PROBES")) std::filesystem::remove_all(dir);
}

TEST_CASE("pair dustcake: the opened sc lattice carries the pulse at the chain speed, as on the engine") {
  DUSTCAKE_REQUIRE_PKG_LMP(lmp);
  const Material m = find_material("silica-pd08");
  const double d0 = aggregate::contact_distance(m, r0, r0);
  const auto agg = lattice(3, 3, 16, d0);
  PulseSetup s;
  s.wave.model = nbody::ModelConfig::normal_only();
  s.wave.force = 9 * 1e-9;
  s.wave.threshold = 2e-12;
  EmbeddedEngine emb;
  const PulseResult E = measure_pulse(emb, agg, s, "");
  const auto dir = fresh_dir("dustcake-pkg-pulse-sc");
  auto lam = engine_in(lmp, dir);
  const PulseResult L = measure_pulse(lam, agg, s, "sc");
  const auto p = contact::pair_properties(m, r0, contact::Geometry::sphere_sphere);
  const double cn = contact::chain_sound_speed(0, r0, p.jkr.delta0, p.jkr.k_n, contact::sphere_mass(r0, m.density));
  const PulseDiff d = pulse_diff(E, L);
  MESSAGE("sc lattice: LAMMPS " << L.speed << " +- " << L.speed_sigma << " m/s, engine " << E.speed << ", chain speed "
                                << cn << " m/s; LAMMPS - engine: " << describe(d));
  REQUIRE(L.measured);
  // The chain bound of the embedded test (the front's broadening: within 1 % below c_n).
  CHECK(L.speed <= cn + 2 * L.speed_sigma);
  CHECK(L.speed >= 0.99 * cn);
  CHECK(L.bins_arrived == 14);
  // A symmetric lattice: the two engines' forces differ only in the order of their sums (1e-10, the package's
  // two-grain bound).
  CHECK(d.arrived_only_one == 0);
  CHECK(d.time <= 1e-10);
  CHECK(d.speed <= 1e-10);
  // The relaxing (compressed by 0.5 delta0, opened) lattice with no push: its free faces expand by themselves, the
  // twins alike, and no grain arrives (the control of test_pulse_moduli.cpp, on LAMMPS).
  const auto squeezed = lattice(3, 3, 16, d0 - 0.5 * p.jkr.delta0);
  PulseSetup z = s;
  z.wave.force = 0;
  z.wave.threshold = 2e-11;
  z.wave.duration = 2e-8;
  const PulseResult Z = measure_pulse(lam, squeezed, z, "sc-zero");
  MESSAGE("relaxing lattice, zero push on LAMMPS: " << Z.wave.responded << " grains arrived over " << Z.wave.steps << " steps");
  CHECK(Z.wave.responded == 0);
  CHECK(Z.wave.steps > 50);
  if (!std::getenv("DUSTCAKE_KEEP_PROBES")) std::filesystem::remove_all(dir);
}

TEST_CASE("LAMMPS engine: the paired zero-push control is refused on stock pair_style granular, naming it") {
  // (No binary is run: the refusal comes before any deck is written.)
  const double d0 = aggregate::contact_distance(find_material("silica-pd08"), r0, r0);
  PulseSetup s;
  nbody::apply_preset("lammps-2021", s.wave.model);
  s.wave.force = 1e-8;
  const auto dir = fresh_dir("dustcake-pkg-pulse-stock");
  lammps::EngineOptions eo;
  eo.root = dir.string();
  lammps::LammpsEngine lam(eo);
  CHECK_THROWS_WITH_AS(measure_pulse(lam, lattice(3, 3, 4, d0), s, "stock"),
                       doctest::Contains("paired zero-push control"), InputError);
  std::filesystem::remove_all(dir);
}
