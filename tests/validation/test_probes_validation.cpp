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
  s.probe.edge_speed = 0.02;  // slow enough to resolve K (docs/experiments.md "Expansion probes", limits)
  s.probe.max_strain = 0.04;
  s.max_filling_factor = 0.305;
  const auto r = run_isotropic(cake, s, false);
  REQUIRE(r.probes.size() == 2);
  for (const auto& p : r.probes) {
    MESSAGE("phi ", p.filling_factor, ": P ", p.pressure, " Pa, K ", p.bulk_modulus, " +- ", p.bulk_modulus_sigma,
            " Pa, T ", p.tensile_strength, " Pa at strain ", p.tensile_strain, ", coordination ", p.coordination);
    CHECK(p.tensile_strength > 0.0);
    CHECK(std::isfinite(p.tensile_strength));
  }
  const auto& hi = r.probes[1];
  // phi = 0.3: K resolved (> 2 sigma); the tension peaks inside the expansion (not at its end).
  CHECK(hi.bulk_modulus > 2.0 * hi.bulk_modulus_sigma);
  CHECK(hi.tensile_strain < 0.9 * s.probe.max_strain);
  // Order of magnitude only (not a fit): Tatsuuma et al. 2019, T ~ 6e5 Pa (r0/0.1um)^-1 (gamma/0.1 J m^-2)
  // phi^1.8 for ice, i.e. 2.5e4 Pa phi^1.8 with PD08 silica (r0 = 0.6 um, gamma = 0.025 J m^-2). At phi = 0.2
  // the tension still rises at the end of the expansion (T is a lower bound), so only phi = 0.3 is compared.
  const double t_lit = 2.5e4 * std::pow(hi.filling_factor, 1.8);
  CHECK(hi.tensile_strength > 0.1 * t_lit);
  CHECK(hi.tensile_strength < 10.0 * t_lit);
  CHECK(r.probes[1].tensile_strength > r.probes[0].tensile_strength);
  // Sound speed of the probe snapshots (PD08's two forces): positive, some grains respond at the far face.
  for (const auto& p : r.probes)
    for (double F : {5e-8, 5e-6}) {
      WaveSetup ws;
      ws.duration = 2e-6;  // the far face responds within ~0.3 us; isolated grains would otherwise run to L / (1 m/s)
      const auto w = measure_sound_speed(p.snapshot, F, ws);
      MESSAGE("phi ", p.filling_factor, ", F ", F, " N: far-end speed ", w.far_mean_speed, " m/s, ", w.responded,
              " of ", w.grains.size(), " responded");
      CHECK(w.responded > 0);
      CHECK(w.far_mean_speed > 0.0);
    }
}
