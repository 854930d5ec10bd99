// The engine seam (experiments/engine.hpp): every experiment runs through the same plan and finish on both
// engines, the embedded one with its `lammps-2021` sub-models and the real lmp, and a LAMMPS run parsed back in
// parse-only mode gives the same result to the bit. Skipped with a message only when lmp is absent (CI has it).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "dustcake/aggregate/builders.hpp"
#include "dustcake/contact/pair.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/experiments/embedded.hpp"
#include "dustcake/lammps/engine.hpp"
#include "dustcake/lammps/experiments.hpp"
#include "dustcake/lammps/runner.hpp"
#include "lammps/lammps_probe.hpp"
#include "support/approx.hpp"
#include "support/lattices.hpp"

using namespace dustcake;

namespace {
constexpr double r0 = 0.6e-6;

nbody::ModelConfig lammps_model(const std::string& damping) {
  nbody::ModelConfig m;
  nbody::apply_preset("lammps-2021", m);
  m[nbody::Kind::damping] = damping;
  return m;
}

struct Engines {
  std::string root;
  experiments::EmbeddedEngine embedded;
  lammps::LammpsEngine lmp, parsed;
  static lammps::EngineOptions options(const std::string& root, bool parse) {
    lammps::EngineOptions o;
    o.root = root;
    o.run.parse_only = parse;
    return o;
  }
  explicit Engines(const std::string& name)
      : root(test::probe_dir(name)), lmp(options(root, false)), parsed(options(root, true)) {}
  ~Engines() {
    if (!std::getenv("DUSTCAKE_KEEP_PROBES")) std::filesystem::remove_all(root);
  }
};

aggregate::Aggregate sc_lattice(int n, double d0) { return test::periodic_bonded_block(n, d0, r0, "silica-pd08"); }
}  // namespace

TEST_CASE("seam: the engines' features and models") {
  experiments::EmbeddedEngine e;
  lammps::LammpsEngine l({});
  CHECK(e.features().flat_walls);
  // Flat walls and oblique impacts with the package; refused per model by check on stock pair_style granular.
  CHECK(l.features().flat_walls);
  CHECK(l.features().oblique_impacts);
  CHECK_FALSE(l.features().checkpoints);
  {
    experiments::CollideSetup cs;
    cs.material = find_material("silica-pd08");
    cs.radius = r0;
    cs.target = experiments::Target::flat;
    nbody::apply_preset("default", cs.model);
    CHECK_NOTHROW(l.check(cs));  // the paper's model: fix wall/dustcake
    cs.model = lammps_model("pd08");
    CHECK_THROWS_AS(l.check(cs), InputError);  // stock pair granular: trap 11
    cs.target = experiments::Target::sphere;
    cs.impact_parameter = 0.3 * r0;
    CHECK_THROWS_AS(l.check(cs), InputError);
    nbody::apply_preset("default", cs.model);
    CHECK_NOTHROW(l.check(cs));
    cs.resolve_events = false;
    CHECK_THROWS_AS(l.check(cs), InputError);  // no unresolved scheme on either
    experiments::CompressSetup ws;
    ws.walls = experiments::WallKind::flat;
    CHECK_NOTHROW(l.check(ws));  // the default preset
    ws.model = lammps_model("pd08");
    CHECK_THROWS_AS(l.check(ws), InputError);
  }
  // The paper's model runs on LAMMPS as it is, through pair_style dustcake (the DUSTCAKE package); the
  // lammps-2021 family on stock pair_style granular. Without the package's binary the paper's model is an error
  // saying how to build it. map_model still says what pair_style granular would make of the paper's model.
  nbody::ModelConfig paper;
  nbody::apply_preset("default", paper);
  CHECK(lammps::LammpsEngine::uses_package(paper));
  CHECK(lammps::LammpsEngine::uses_package(nbody::ModelConfig{}));
  CHECK_FALSE(lammps::LammpsEngine::uses_package(lammps_model("pd08")));
  const auto stock = l.use_model(lammps_model("pd08"));
  CHECK(stock.runs == lammps_model("pd08"));
  CHECK(stock.substituted.empty());
  CHECK(stock.refused.empty());
  if (lammps::find_package_lmp()) {
    const auto use = l.use_model(paper);
    CHECK(use.runs == paper);
    CHECK(use.substituted.empty());
    CHECK(use.refused.empty());
    CHECK(experiments::choose_model(l, paper, {nbody::Kind::asperity}).config == paper);
  } else {
    CHECK_THROWS_AS(l.use_model(paper), Error);
  }
  const auto mm = lammps::map_model(paper);
  CHECK(mm.runs == lammps_model("pd08"));
  CHECK(mm.substituted.size() == 4);
  REQUIRE(mm.refused_kinds.size() == 1);
  CHECK(mm.refused_kinds.front().kind == nbody::Kind::asperity);
  CHECK(experiments::choose_model(e, paper, {nbody::Kind::asperity}).config == paper);
  // The prediction follows the model the engine runs: LAMMPS's load-controlled rupture.
  experiments::CollideSetup s;
  s.material = find_material("silica-pd08");
  s.radius = r0;
  s.model = nbody::ModelConfig{};
  const auto pair = experiments::collision_pair(s);
  CHECK_REL(experiments::predicted_critical_velocity(e, s), contact::v_crit_energy(pair.E_cycle, pair.mu), 1e-12);
  s.model = lammps_model("none");  // stock pair granular: LAMMPS's load-controlled rupture
  CHECK_REL(experiments::predicted_critical_velocity(l, s),
            contact::v_crit_energy(contact::cycle_energy_load_controlled(pair.jkr), pair.mu), 1e-12);
}

TEST_CASE("seam: collide, chain and vibrate on both engines, and parsed back") {
  DUSTCAKE_REQUIRE_LMP();
  Engines en("seam_small");
  // collide: the undamped LAMMPS threshold on both engines, verdicts below and above it.
  experiments::CollideSetup c;
  c.material = find_material("silica-pd08");
  c.radius = r0;
  c.model = lammps_model("none");
  c.dt_fraction = 1.0 / 1000.0;
  const double v_s = experiments::predicted_critical_velocity(en.lmp, c);
  for (double f : {0.7, 1.5}) {
    const std::string run = "collide" + std::to_string(static_cast<int>(10 * f));
    const auto a = experiments::collide(en.embedded, c, f * v_s, run);
    const auto b = experiments::collide(en.lmp, c, f * v_s, run);
    const auto p = experiments::collide(en.parsed, c, f * v_s, run);
    CHECK(a.stuck == (f < 1));
    CHECK(b.stuck == a.stuck);
    CHECK(p.stuck == b.stuck);
    CHECK(p.restitution == b.restitution);
    CHECK(p.contact_time == b.contact_time);
  }
  // chain: the same arrival on both engines to a step (tests/lammps/test_experiments.cpp); parse-only exact.
  experiments::ChainSetup ch;
  ch.material = c.material;
  ch.radius = r0;
  ch.grains = 12;
  ch.model = lammps_model("none");
  const auto ea = experiments::chain(en.embedded, ch, "chain");
  const auto la = experiments::chain(en.lmp, ch, "chain");
  const auto pa = experiments::chain(en.parsed, ch, "chain");
  CHECK_REL(la.speed_velocity_peak, ea.speed_velocity_peak, 0.02);
  CHECK(pa.speed_velocity_peak == la.speed_velocity_peak);
  CHECK(pa.t_threshold == la.t_threshold);
  // vibrate: the pair stays compressed (delta > 0), where jkr/lammps-2021 and LAMMPS's jkr are one curve, with
  // the same damping F = -c v_n and velocity Verlet at the same dt: only round-off separates the records.
  experiments::VibrateSetup vs;
  vs.material = c.material;
  vs.radius = r0;
  vs.periods = 30;
  vs.model = lammps_model("pd08");
  const auto ev = experiments::vibration(en.embedded, vs, "vibrate");
  const auto lv = experiments::vibration(en.lmp, vs, "vibrate");
  const auto pv = experiments::vibration(en.parsed, vs, "vibrate");
  REQUIRE(lv.t.size() == ev.t.size());
  CHECK_REL(lv.energy_left(25), ev.energy_left(25), 1e-9);
  CHECK(std::isnan(lv.max_rel_drift));  // LAMMPS books no dissipation
  CHECK(ev.max_rel_drift < 1e-2);
  CHECK(pv.energy_left(25) == lv.energy_left(25));
  // Parse-only refuses a directory whose deck is not the one these inputs write.
  vs.amplitude = 0.4;
  CHECK_THROWS_AS(experiments::vibration(en.parsed, vs, "vibrate"), InputError);
  CHECK_THROWS_AS(experiments::vibration(en.parsed, vs, "never-run"), IoError);
}

TEST_CASE("seam: wave, periodic compression and the deformations on both engines, and parsed back") {
  DUSTCAKE_REQUIRE_LMP();
  Engines en("seam_box");
  const Material m = find_material("silica-pd08");
  const auto pair = contact::pair_properties(m, r0, contact::Geometry::sphere_sphere);
  const double d0 = aggregate::contact_distance(m, r0, r0);
  // wave: a bonded block pushed from below: the same grains respond within a step (test_experiments.cpp).
  experiments::WaveSetup ws;
  ws.force = 5e-8;
  ws.model = lammps_model("pd08");
  const auto block = aggregate::bonded_cubic_block(3, 3, 6, d0, r0, "silica-pd08");
  const auto ew = experiments::wave(en.embedded, block, ws, "wave");
  const auto lw = experiments::wave(en.lmp, block, ws, "wave");
  const auto pw = experiments::wave(en.parsed, block, ws, "wave");
  REQUIRE(lw.grains.size() == ew.grains.size());
  CHECK(lw.responded == ew.responded);
  for (std::size_t k = 0; k < ew.grains.size(); ++k) CHECK(std::abs(lw.grains[k].time - ew.grains[k].time) <= ew.dt);
  CHECK(pw.far_mean_speed == lw.far_mean_speed);
  // The sc lattice stretched along z (uniaxial) and sheared (+z, -x): sigma_zz = F_JKR(2 r0 - d_z)/d0^2 on both
  // engines. The engine evaluates r_ij after the box step, LAMMPS inside the force loop (r_ij of the step
  // before): their stresses differ by d_z(k-1)/d_z(k) - 1 ~ v dt / L0 (test_experiments.cpp, the isotropic case).
  const auto snap = sc_lattice(5, d0);
  for (auto mode : {experiments::DeformMode::uniaxial, experiments::DeformMode::pure_shear}) {
    experiments::StrengthSetup s;
    s.mode = mode;
    s.model = lammps_model("none");
    s.edge_speed = 3e-3;
    s.max_strain = 1e-4;
    s.sample_steps = 20;
    const std::string run = "deform-" + experiments::to_string(mode);
    const auto a = experiments::strength(en.embedded, snap, s, run);
    const auto b = experiments::strength(en.lmp, snap, s, run);
    const auto p = experiments::strength(en.parsed, snap, s, run);
    REQUIRE(a.record.samples.size() == b.record.samples.size());
    CHECK(b.record.stop_reason == a.record.stop_reason);
    const double tol = 2.0 * s.edge_speed * a.record.dt / (5 * d0);
    for (std::size_t k = 0; k < a.record.samples.size(); ++k) {
      const auto& x = a.record.samples[k];
      const auto& y = b.record.samples[k];
      CHECK_REL(y.time, x.time, 1e-9);
      CHECK_REL(y.axis_strain.z(), x.axis_strain.z(), 1e-6);
      CHECK_REL(y.stress.z(), x.stress.z(), tol);
      if (mode == experiments::DeformMode::pure_shear) CHECK_REL(y.stress.x(), x.stress.x(), tol);
    }
    CHECK_REL(b.modulus, a.modulus, 1e-3);
    CHECK_REL(a.modulus, pair.jkr.k_n / d0, 0.02);
    CHECK(p.peak_stress == b.peak_stress);
    CHECK(p.record.samples.size() == b.record.samples.size());
  }
  // Frames of a LAMMPS deformation (Engine::deform hooks: `tensile --snapshot/--trajectory`): parsed from a dump
  // of every sample, the same samples as the embedded engine's frames; the lattice moves affinely, so the final
  // frame is the start frame scaled by the box; every pair still overlaps (3 N contacts); parse-only the same.
  {
    experiments::StrengthSetup s;
    s.mode = experiments::DeformMode::uniaxial;
    s.model = lammps_model("none");
    s.edge_speed = 3e-3;
    s.max_strain = 1e-4;
    s.sample_steps = 20;
    auto collect = [](std::vector<experiments::DeformFrame>& v) {
      experiments::DeformHooks h;
      h.frame_every = 4;
      h.on_frame = [&v](const experiments::DeformFrame& f) { v.push_back(f); };
      return h;
    };
    std::vector<experiments::DeformFrame> fe, fl, fp;
    const auto a = experiments::strength(en.embedded, snap, s, collect(fe), "frames");
    const auto b = experiments::strength(en.lmp, snap, s, collect(fl), "frames");
    experiments::strength(en.parsed, snap, s, collect(fp), "frames");
    REQUIRE(fl.size() == fe.size());
    REQUIRE(fp.size() == fl.size());
    REQUIRE(fl.size() >= 3);
    const auto& f0 = fl.front();
    const auto& f1 = fl.back();
    CHECK(f1.final);
    CHECK(f1.sample == static_cast<long>(b.record.samples.size()));
    for (std::size_t i = 0; i < fl.size(); ++i) {
      CHECK(fl[i].sample == fe[i].sample);
      CHECK(fl[i].step == fe[i].step);
      CHECK(fl[i].grains.size() == snap.size());
      CHECK(fl[i].grains.contacts.size() == 3 * snap.size());
      CHECK(fp[i].grains.position == fl[i].grains.position);
    }
    const Eigen::Vector3d Ls = f0.grains.box_hi - f0.grains.box_lo, Lf = f1.grains.box_hi - f1.grains.box_lo;
    for (int k = 0; k < 3; ++k) CHECK_REL(Lf[k], b.record.samples.back().lengths[k], 1e-12);
    for (std::size_t g = 0; g < snap.size(); ++g)
      for (int k = 0; k < 3; ++k) {
        double d = (f1.grains.position[g][k] - f1.grains.box_lo[k]) -
                   (f0.grains.position[g][k] - f0.grains.box_lo[k]) * Lf[k] / Ls[k];
        d -= std::round(d / Lf[k]) * Lf[k];
        CHECK(std::abs(d) <= 1e-9 * d0);
      }
    (void)a;
  }
  // The isotropic expansion probe (`tensile`) on both engines: the same unloading modulus.
  experiments::ProbeSetup pr;
  pr.max_strain = 2e-4;
  pr.modulus_strain = 1e-4;
  pr.smoothing_strain = 0;
  experiments::IsotropicSetup is;
  is.model = lammps_model("none");
  is.edge_speed = 3e-3;
  is.sample_steps = 20;
  const auto ep = experiments::probe(en.embedded, snap, pr, is, "probe");
  const auto lp = experiments::probe(en.lmp, snap, pr, is, "probe");
  const auto pp = experiments::probe(en.parsed, snap, pr, is, "probe");
  CHECK_REL(lp.bulk_modulus, ep.bulk_modulus, 1e-3);
  CHECK(pp.bulk_modulus == lp.bulk_modulus);
  // The periodic compression through the engines (compress_box): same samples (test_experiments.cpp has the
  // closed form); parse-only exact.
  experiments::IsotropicSetup cs;
  cs.model = lammps_model("pd08");
  cs.edge_speed = 1.0;
  cs.sample_steps = 20;
  cs.max_filling_factor = 0.53;
  cs.max_pressure = 1e11;
  experiments::RunControl rc;
  rc.progress = false;
  const auto eb = en.embedded.compress_box(snap, cs, rc, {}, "box");
  const auto lb = en.lmp.compress_box(snap, cs, rc, {}, "box");
  const auto pb = en.parsed.compress_box(snap, cs, rc, {}, "box");
  REQUIRE(lb.result.samples.size() == eb.result.samples.size());
  CHECK(lb.result.stop_reason == eb.result.stop_reason);
  CHECK_REL(lb.result.samples.back().pressure, eb.result.samples.back().pressure, 2.0 * cs.edge_speed * eb.result.dt / (5 * d0));
  CHECK(pb.result.samples.back().pressure == lb.result.samples.back().pressure);
  // What LAMMPS cannot do is refused before it runs.
  rc.checkpoint_path = "x.h5";
  CHECK_THROWS_AS(en.lmp.compress_box(snap, cs, rc, {}, "box2"), InputError);
}
