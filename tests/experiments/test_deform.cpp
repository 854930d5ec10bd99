// Diagonal deformations of a periodic box (experiments/deform.hpp) on the embedded engine, against the closed
// form of a bonded simple-cubic lattice: in a perfect sc lattice deformed affinely every grain stays at its
// lattice site (no net force) and no bond turns, so the virial stress is exactly the bond force over the cross-
// section per bond, sigma_kk = F_JKR(2 r0 - d_k) / (d_i d_j), and to first order in the strain
// sigma_kk = -k_n d_k0 e_k / d0^2 = -(k_n / d0) e_k per bond (k_n the normal stiffness at equilibrium).
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include "dustcake/aggregate/builders.hpp"
#include "dustcake/aggregate/io.hpp"
#include "dustcake/contact/pair.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/experiments/deform.hpp"
#include "dustcake/experiments/embedded.hpp"
#include "dustcake/experiments/engine.hpp"
#include "dustcake/experiments/isotropic.hpp"
#include "dustcake/nbody/system.hpp"
#include "support/approx.hpp"
#include "support/lattices.hpp"

using namespace dustcake;

namespace {
constexpr double r0 = 0.6e-6;

// A periodic n^3 sc lattice at the equilibrium distance d0 (edge n d0).
aggregate::Aggregate sc_lattice(int n, double d0) { return test::periodic_bonded_block(n, d0, r0, "silica-pd08"); }

experiments::StrengthSetup setup(experiments::DeformMode mode, double max_strain) {
  experiments::StrengthSetup s;
  s.mode = mode;
  s.axis = 2;
  s.model = nbody::ModelConfig{};  // JKR + Wada springs, no damping: the springs stay unloaded in an affine sc stretch
  s.edge_speed = 3e-3;             // strain rate ~ 500/s: ~2000 steps to 1e-4
  s.max_strain = max_strain;
  s.sample_steps = 20;
  return s;
}
}  // namespace

TEST_CASE("deform: uniaxial stretch of the sc lattice, sigma_zz = F_JKR(2 r0 - d_z) / d0^2 at every sample") {
  const Material m = find_material("silica-pd08");
  const auto pair = contact::pair_properties(m, r0, contact::Geometry::sphere_sphere);
  const double d0 = aggregate::contact_distance(m, r0, r0);
  const int n = 5;
  const auto snap = sc_lattice(n, d0);
  const auto s = setup(experiments::DeformMode::uniaxial, 1e-4);
  experiments::EmbeddedEngine engine;
  const auto r = experiments::strength(engine, snap, s, "");
  REQUIRE(r.record.samples.size() >= 20);
  CHECK(r.record.stop_reason == "strain reached --max-strain");
  const double L0 = n * d0, dt = r.record.dt, S = static_cast<double>(s.sample_steps);
  // Step k's forces come from the box of step k-1 (the engine steps, then scales the box); z-bond length
  // d_z(k) = d0 (1 + v k dt / L0) with v the edge speed (mean edge = z edge here, L_z0 = L0).
  auto expected = [&](std::size_t sample) {
    double sum = 0;
    for (long q = 1; q <= s.sample_steps; ++q) {
      const double k = static_cast<double>(sample) * S + static_cast<double>(q);
      const double dz = d0 * (1.0 + s.edge_speed * (k - 1.0) * dt / L0);
      sum += pair.jkr.force(2.0 * r0 - dz) / (d0 * d0);
    }
    return sum / S;
  };
  for (std::size_t k = 0; k < r.record.samples.size(); ++k) {
    const auto& x = r.record.samples[k];
    // Only round-off separates the engine from the closed form (F(delta) through a(delta), a cubic root): 1e-9.
    CHECK_REL(x.stress.z(), expected(k), 1e-9);
    // x and y bonds keep their equilibrium length: no stress there (F(delta0) = 0 to round-off of k_n delta0 1e-15).
    CHECK(std::abs(x.stress.x()) <= 1e-9 * std::abs(x.stress.z()) + 1e-12 * pair.jkr.k_n * pair.jkr.delta0 / (d0 * d0));
    CHECK(std::abs(x.stress.y()) <= 1e-9 * std::abs(x.stress.z()) + 1e-12 * pair.jkr.k_n * pair.jkr.delta0 / (d0 * d0));
    CHECK_REL(x.coordination, 6.0, 1e-12);
    CHECK_REL(x.axis_strain.x() + 1.0, 1.0, 1e-14);
  }
  // The response is tension: S = -sigma_zz > 0, rising; the initial modulus is k_n / d0 per bond to first order.
  // The curvature of F(delta) changes the slope by ~ (strain d0) F''/F' over the fit window: d0 e_max / delta0.
  CHECK(r.peak_stress > 0);
  CHECK_FALSE(r.peak_passed);  // still rising at 1e-4: a bound, flagged
  CHECK_REL(r.modulus, pair.jkr.k_n / d0, 0.1 * s.max_strain * d0 / pair.jkr.delta0 + 1e-3);
}

TEST_CASE("deform: pure shear of the sc lattice: sigma_zz = -sigma_xx to first order, no pressure (control)") {
  const Material m = find_material("silica-pd08");
  const auto pair = contact::pair_properties(m, r0, contact::Geometry::sphere_sphere);
  const double d0 = aggregate::contact_distance(m, r0, r0);
  const auto snap = sc_lattice(5, d0);
  const auto s = setup(experiments::DeformMode::pure_shear, 1e-4);
  experiments::EmbeddedEngine engine;
  const auto r = experiments::strength(engine, snap, s, "");
  REQUIRE(r.record.samples.size() >= 20);
  const double kd = pair.jkr.k_n / d0;
  for (const auto& x : r.record.samples) {
    // z stretched, x (axis 2 + 1 mod 3 = 0) shrunk at the same rate, y fixed.
    CHECK(x.axis_strain.z() > 0);
    // The box edges are advanced by a factor every step: their round-off grows as steps x 2^-52 (absolute strain).
    CHECK(std::abs(x.axis_strain.x() + x.axis_strain.z()) <= 4.0 * static_cast<double>(r.record.steps) * 2.3e-16);
    CHECK(x.stress.z() < 0);
    CHECK(x.stress.x() > 0);
    // First order: sigma_zz = -k e / d0, sigma_xx = +k e / d0, so P = trace/3 vanishes to O(e^2): the bound
    // |P| <= (d0 e / delta0) |sigma_zz| from the curvature of F(delta) over the strain.
    // The forces of a step come from the box of the step before: the strain they see lags by one step.
    const double e = x.axis_strain.z() - s.edge_speed * r.record.dt / (5 * d0);
    CHECK(std::abs(x.pressure) <= 2.0 * (d0 * e / pair.jkr.delta0) * std::abs(x.stress.z()));
    CHECK_REL(experiments::tensile_response(r.plan, x), kd * e, 2.0 * d0 * e / pair.jkr.delta0 + 1e-3);
  }
}

TEST_CASE("deform: the stop rules (stress fallen from its peak, bad plans refused)") {
  const Material m = find_material("silica-pd08");
  const double d0 = aggregate::contact_distance(m, r0, r0);
  const auto snap = sc_lattice(5, d0);
  experiments::EmbeddedEngine engine;
  // Stretched until the bonds break: the response rises to the pull-off force per bond and falls; with
  // stress_fraction 0.5 the run stops once it is below half its peak, and the peak is a strength.
  auto s = setup(experiments::DeformMode::uniaxial, 0.05);
  s.edge_speed = 0.5;
  s.stress_fraction = 0.5;
  const auto r = experiments::strength(engine, snap, s, "");
  CHECK(r.record.stop_reason == "stress fell below --stress-fraction of its peak");
  CHECK(r.peak_passed);
  const auto pair = contact::pair_properties(m, r0, contact::Geometry::sphere_sphere);
  // At most the pull-off force Fc per bond over d0^2 (plus the dynamic overshoot of a fast pull: 10 %).
  CHECK(r.peak_stress <= 1.1 * pair.jkr.Fc / (d0 * d0));
  CHECK(r.peak_stress >= 0.5 * pair.jkr.Fc / (d0 * d0));
  experiments::DeformPlan bad;
  CHECK_THROWS_AS(bad.validate(), InputError);  // no rate
  auto s2 = setup(experiments::DeformMode::uniaxial, 0.0);
  CHECK_THROWS_AS(experiments::strength(engine, snap, s2, ""), InputError);
  auto open = snap;
  open.periodic = {true, true, false};
  CHECK_THROWS_AS(experiments::strength(engine, open, setup(experiments::DeformMode::uniaxial, 1e-4), ""), InputError);
}

TEST_CASE("deform: an isotropic expansion plan is the probe's (bitwise the expansion probe)") {
  const Material m = find_material("silica-pd08");
  const double d0 = aggregate::contact_distance(m, r0, r0);
  const auto snap = sc_lattice(5, d0);
  experiments::ProbeSetup p;
  p.max_strain = 2e-4;
  p.modulus_strain = 1e-4;
  p.smoothing_strain = 0;
  experiments::IsotropicSetup s;
  s.model = nbody::ModelConfig{};
  s.edge_speed = 3e-3;
  s.sample_steps = 20;
  const auto a = experiments::run_probe(snap, p, s);
  experiments::EmbeddedEngine engine;
  const auto b = experiments::probe(engine, snap, p, s, "");
  REQUIRE(a.curve.size() == b.curve.size());
  for (std::size_t k = 0; k < a.curve.size(); ++k) CHECK(a.curve[k].pressure == b.curve[k].pressure);
  CHECK(a.bulk_modulus == b.bulk_modulus);
  // The isotropic response is -P: the sample mean of the diagonal, P = trace/3 to round-off.
  for (const auto& x : b.curve) CHECK_REL(x.stress.mean(), x.pressure, 1e-12);
}

TEST_CASE("deform: frames (DeformHooks): the start, every frame_every samples and the final state, the record unchanged") {
  // The sc lattice stretched along z: every grain stays at its affinely moved lattice site (no net force), so
  // each frame is the start lattice scaled per axis by the box of that step, with all 3 N bonds.
  const Material m = find_material("silica-pd08");
  const double d0 = aggregate::contact_distance(m, r0, r0);
  const int n = 5;
  const auto snap = sc_lattice(n, d0);
  const auto s = setup(experiments::DeformMode::uniaxial, 1e-4);
  experiments::EmbeddedEngine engine;
  const auto plain = experiments::strength(engine, snap, s, "");
  std::vector<experiments::DeformFrame> frames;
  experiments::DeformHooks hooks;
  hooks.frame_every = 7;
  hooks.on_frame = [&](const experiments::DeformFrame& f) { frames.push_back(f); };
  const auto r = experiments::strength(engine, snap, s, hooks, "");
  // The hooks only observe: the same record to the bit.
  REQUIRE(r.record.samples.size() == plain.record.samples.size());
  for (std::size_t k = 0; k < r.record.samples.size(); ++k) {
    CHECK(r.record.samples[k].stress == plain.record.samples[k].stress);
    CHECK(r.record.samples[k].lengths == plain.record.samples[k].lengths);
  }
  CHECK(r.record.steps == plain.record.steps);
  // Frames at samples 0, 7, 14, ... and the last one (once, final).
  const auto ns = static_cast<long>(r.record.samples.size());
  std::vector<long> want;
  for (long k = 0; k <= ns; k += 7) want.push_back(k);
  if (want.back() != ns) want.push_back(ns);
  REQUIRE(frames.size() == want.size());
  const Eigen::Vector3d L0 = snap.box_hi - snap.box_lo;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const auto& f = frames[i];
    CHECK(f.sample == want[i]);
    CHECK(f.step == f.sample * s.sample_steps);
    CHECK(f.final == (i + 1 == frames.size()));
    REQUIRE(f.grains.size() == snap.size());
    CHECK(f.grains.contacts.size() == 3 * snap.size());
    CHECK(f.grains.contact_n1.size() == f.grains.contacts.size());
    CHECK((f.grains.periodic[0] && f.grains.periodic[1] && f.grains.periodic[2]));
    const Eigen::Vector3d L = f.grains.box_hi - f.grains.box_lo;
    if (f.sample > 0) CHECK(L == r.record.samples[static_cast<std::size_t>(f.sample - 1)].lengths);
    if (f.step > 0) CHECK_REL(f.time, static_cast<double>(f.step) * r.record.dt, 1e-12);
    // Positions: the affine image of the start lattice (minimum image: a grain may have been wrapped).
    for (std::size_t g = 0; g < snap.size(); ++g)
      for (int a = 0; a < 3; ++a) {
        const double want_x = (snap.position[g][a] - snap.box_lo[a]) * L[a] / L0[a];
        double d = (f.grains.position[g][a] - f.grains.box_lo[a]) - want_x;
        d -= std::round(d / L[a]) * L[a];
        CHECK(std::abs(d) <= 1e-9 * d0);
      }
  }
  // The final state round-trips through the snapshot file (what `tensile --snapshot` writes).
  const std::string path = (std::filesystem::temp_directory_path() / "dustcake_deform_final.h5").string();
  aggregate::write_hdf5(frames.back().grains, path);
  const auto back = aggregate::read_hdf5(path);
  std::filesystem::remove(path);
  REQUIRE(back.size() == snap.size());
  CHECK(back.position == frames.back().grains.position);
  CHECK(back.contacts == frames.back().grains.contacts);
  CHECK(back.box_hi == frames.back().grains.box_hi);
  // frame_every 0: the start and the final state only; a negative interval is refused.
  frames.clear();
  hooks.frame_every = 0;
  experiments::strength(engine, snap, s, hooks, "");
  CHECK(frames.size() == 2);
  hooks.frame_every = -1;
  CHECK_THROWS_AS(experiments::strength(engine, snap, s, hooks, ""), InputError);
}
