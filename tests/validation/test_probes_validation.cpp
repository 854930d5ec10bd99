// Long validation run of the expansion probes (docs/validation.md "Tensile strength and bulk modulus"): the
// 292-grain periodic PD08 cake (`aggregate build rbd --periodic -n 300 --width 12.2um -s 1`) compressed
// isotropically at 0.1 m/s with probes at phi = 0.2 and 0.3, and the sound speed of the probe snapshots.
// A few minutes of CPU.
#include <doctest/doctest.h>

#include <cmath>

#include "dustcake/aggregate/builders.hpp"
#include "dustcake/experiments/isotropic.hpp"
#include "dustcake/experiments/wave.hpp"
#include "support/approx.hpp"

using namespace dustcake;
using namespace dustcake::experiments;

TEST_CASE("probes: the periodic PD08 cake has a finite tensile strength and bulk modulus, growing with phi") {
  aggregate::BuildOptions o;
  o.kind = aggregate::Kind::rbd;
  o.periodic = true;
  o.grains = 300;
  o.substrate_width = 12.2e-6;
  o.seed = 1;
  const auto cake = aggregate::build(o);
  IsotropicSetup s;
  s.edge_speed = 0.1;
  s.probe_phi = {0.2, 0.3};
  s.max_filling_factor = 0.305;
  const auto r = run_isotropic(cake, s, false);
  REQUIRE(r.probes.size() == 2);
  for (const auto& p : r.probes) {
    MESSAGE("phi ", p.filling_factor, ": P ", p.pressure, " Pa, K ", p.bulk_modulus, " +- ", p.bulk_modulus_sigma,
            " Pa, T ", p.tensile_strength, " Pa at strain ", p.tensile_strain, ", coordination ", p.coordination);
    CHECK(p.bulk_modulus > 0.0);
    CHECK(p.bulk_modulus_sigma < 0.5 * p.bulk_modulus);
    CHECK(p.tensile_strength > 0.0);
    CHECK(std::isfinite(p.tensile_strength));
    // Order of magnitude only (not a fit): Tatsuuma et al. 2019, T ~ 6e5 Pa (r0/0.1um)^-1 (gamma/0.1 J m^-2)
    // phi^1.8 for ice, i.e. 2.5e4 Pa phi^1.8 with PD08 silica (r0 = 0.6 um, gamma = 0.025 J m^-2).
    const double t_lit = 2.5e4 * std::pow(p.filling_factor, 1.8);
    CHECK(p.tensile_strength > 0.1 * t_lit);
    CHECK(p.tensile_strength < 10.0 * t_lit);
  }
  CHECK(r.probes[1].tensile_strength > r.probes[0].tensile_strength);
  CHECK(r.probes[1].bulk_modulus > r.probes[0].bulk_modulus);
  // Sound speed of the probe snapshots (PD08's two forces): positive, some grains respond at the far face.
  for (const auto& p : r.probes)
    for (double F : {5e-8, 5e-6}) {
      const auto w = measure_sound_speed(p.snapshot, F);
      MESSAGE("phi ", p.filling_factor, ", F ", F, " N: far-end speed ", w.far_mean_speed, " m/s, ", w.responded,
              " of ", w.grains.size(), " responded");
      CHECK(w.responded > 0);
      CHECK(w.far_mean_speed > 0.0);
    }
}
