// Long validation of the controlled pulse speed (docs/validation.md "Sound speed", docs/experiments.md "Pulse
// speed"): 250-grain periodic RBD cakes of silica-pd08 (0.6 um) and ice-wada (0.1 um) compressed isotropically at
// the table campaign's strain rates, snapshots at phi 0.2 .. 0.45; on each snapshot the pulse speed with its paired
// zero-push control. The chain bound: a measured speed above the normal chain speed at phi <= 0.45 (or 1.3 times
// it at any phi) fails. The zero-push control gives no signal. Minutes of CPU.
#include <doctest/doctest.h>

#include <cmath>

#include "dustcake/aggregate/builders.hpp"
#include "dustcake/experiments/isotropic.hpp"
#include "dustcake/experiments/wave.hpp"
#include "dustcake/tables/assemble.hpp"
#include "dustcake/tables/build.hpp"
#include "support/approx.hpp"

using namespace dustcake;
using namespace dustcake::experiments;

namespace {
void check_material(const std::string& material, double r0) {
  const Material m = find_material(material);
  aggregate::BuildOptions o;
  o.kind = aggregate::Kind::rbd;
  o.periodic = true;
  o.grains = 250;
  o.radius = r0;
  o.material = material;
  o.substrate_width = std::cbrt(250 * 4.0 / 3.0 * M_PI * r0 * r0 * r0 / 0.15);  // the campaign's width
  o.seed = 1;
  const auto cake = aggregate::build(o);
  IsotropicSetup s;
  s.model = nbody::preset_for("default", m);
  s.edge_speed = tables::campaign_strain_rate(m, r0) * isotropic_initial_box(cake).length().mean();
  s.snapshot_phi = {0.2, 0.3, 0.4, 0.45};
  s.max_filling_factor = 0.46;
  s.max_pressure = 1e9;
  const auto r = run_isotropic(cake, s, false);
  REQUIRE(r.snapshots.size() == 4);
  PulseSetup ps;
  ps.wave.model = s.model;
  ps.wave.force = tables::campaign_sound_force(m, r0);
  for (const auto& snap : r.snapshots) {
    const auto p = measure_pulse(snap.cake, ps);
    const double bound = tables::chain_sound_speed_bound(m, r0, snap.filling_factor);
    MESSAGE(material << " phi " << snap.filling_factor << ": pulse speed " << p.speed << " +- " << p.speed_sigma
                     << " m/s (" << p.bins_arrived - p.outliers << " bins, " << p.outliers << " outliers), chain bound " << bound
                     << " m/s, far-end mean of the pushed signal " << p.wave.far_mean_speed);
    REQUIRE(p.measured);
    CHECK(p.speed <= bound);
    CHECK(p.speed <= 1.3 * tables::chain_sound_speed_bound(m, r0, 0.3));
    CHECK(p.speed_sigma < 0.5 * p.speed);
  }
  // The zero-push control on the densest snapshot (the one that relaxes most once opened): no signal.
  PulseSetup c = ps;
  c.wave.force = 0;
  c.wave.duration = 1e-6;
  const auto z = measure_pulse(r.snapshots.back().cake, c);
  CHECK(z.wave.responded == 0);
  CHECK_FALSE(z.measured);
}
}  // namespace

TEST_CASE("pulse speed: compressed silica-pd08 cakes stay below the chain bound, the zero-push control is silent") {
  check_material("silica-pd08", 0.6e-6);
}

TEST_CASE("pulse speed: compressed ice-wada cakes stay below the chain bound, the zero-push control is silent") {
  check_material("ice-wada", 0.1e-6);
}
